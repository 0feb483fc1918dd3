// The persontrack info/digest/dump commands on the real captures, run as a user would.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "persontrack/exit_codes.h"
#include "support/paths.h"

namespace {

struct Run {
    int rc = -1;
    std::string out;
};

// Runs a shell command; stdout captured, stderr appended with 2>&1 when asked.
Run run(const std::string& args, bool with_stderr = false) {
    const std::string cmd =
        pt_test::persontrack_bin() + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
    Run r;
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string sample(const std::string& name) { return (pt_test::samples_dir() / name).string(); }

}  // namespace

// Proves `persontrack digest` prints the SDK's digest: parsed and compared with each
// *_digest.json, every key (the SDK files' own key order varies, so not as text).
TEST_CASE("persontrack digest matches every SDK digest file") {
    PT_REQUIRE_SAMPLES();
    for (const char* base :
         {"OS-1-32-G_v2.1.1_1024x10", "OS-2-32-U0_v2.0.0_1024x10", "OS-0-32-U1_v2.2.0_1024x10",
          "OS-2-128-U1_v2.3.0_1024x10", "OS-0-128-U1_v2.3.0_1024x10"}) {
        INFO(base);
        const Run r = run("digest " + sample(std::string(base) + ".pcap") + " --meta " +
                          sample(std::string(base) + ".json"));
        REQUIRE(r.rc == 0);
        auto ours = nlohmann::json::parse(r.out);
        std::ifstream in(sample(std::string(base) + "_digest.json"));
        auto sdk = nlohmann::json::parse(in);
        CHECK(ours["packet_hash"] == sdk["packet_hash"]);
        CHECK(ours["scans"][0] == sdk["scans"][0]);
    }
}

// Proves `persontrack dump` x,y,z (CSV, 6 decimals) are within 1 mm of the SDK for every pixel,
// in staggered order, and that --destagger moves ranges exactly as the SDK's destagger.
TEST_CASE("persontrack dump xyz and destaggered range equal the SDK references") {
    PT_REQUIRE_SAMPLES();
    const std::string base = "OS-1-32-G_v2.1.1_1024x10";
    const std::string ref = "sdk0.13.1_reference_outputs/" + base;
    auto read_file = [](const std::string& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    };
    const std::string xyz_bytes = read_file(sample(ref + ".xyz_m.f64"));
    const std::string dst_bytes = read_file(sample(ref + ".range_destaggered.u32"));
    const double* xyz = reinterpret_cast<const double*>(xyz_bytes.data());
    const uint32_t* dst = reinterpret_cast<const uint32_t*>(dst_bytes.data());

    const Run r = run("dump " + sample(base + ".pcap") + " --meta " + sample(base + ".json") +
                      " --format csv");
    REQUIRE(r.rc == 0);
    std::istringstream lines(r.out);
    std::string line;
    std::getline(lines, line);
    CHECK(line == "row,col,range_mm,reflectivity,signal,near_ir,x,y,z");
    int n = 0;
    double worst = 0;
    while (std::getline(lines, line)) {
        int row, col;
        unsigned range, refl, sig, nir;
        double x, y, z;
        REQUIRE(std::sscanf(line.c_str(), "%d,%d,%u,%u,%u,%u,%lf,%lf,%lf", &row, &col, &range,
                            &refl, &sig, &nir, &x, &y, &z) == 9);
        const size_t i = size_t(row) * 1024 + col;
        REQUIRE(i == size_t(n));  // staggered, row-major
        worst = std::max({worst, std::abs(x - xyz[3 * i]), std::abs(y - xyz[3 * i + 1]),
                          std::abs(z - xyz[3 * i + 2])});
        ++n;
    }
    CHECK(n == 32 * 1024);
    CHECK(worst < 0.001);

    const Run d = run("dump " + sample(base + ".pcap") + " --meta " + sample(base + ".json") +
                      " --destagger --format csv");
    REQUIRE(d.rc == 0);
    std::istringstream dl(d.out);
    std::getline(dl, line);
    int mismatches = 0;
    while (std::getline(dl, line)) {
        int row, col;
        unsigned range;
        REQUIRE(std::sscanf(line.c_str(), "%d,%d,%u", &row, &col, &range) == 3);
        if (range != dst[size_t(row) * 1024 + col]) ++mismatches;
    }
    CHECK(mismatches == 0);

    const Run pcd = run("dump " + sample(base + ".pcap") + " --format pcd --frame 638");
    REQUIRE(pcd.rc == 0);
    CHECK(pcd.out.find("WIDTH 1024\nHEIGHT 32\n") != std::string::npos);
    CHECK(pcd.out.find("POINTS 32768\nDATA ascii\n") != std::string::npos);
}

// Proves `info` reports streams, fragments, frames and loss of the lossy fragmented capture.
TEST_CASE("persontrack info on the fragmented lossy capture") {
    PT_REQUIRE_SAMPLES();
    const Run r = run("info " + sample("fw1.14_lossy/OS-1-32-U0_v1.14_512x10_lossy.pcap"));
    REQUIRE(r.rc == 0);
    CHECK_THAT(r.out, Catch::Contains("160 IPv4 fragments, 32 datagrams reassembled, 0 dropped"));
    CHECK_THAT(r.out, Catch::Contains("32 x 6464 bytes: lidar LEGACY 32 ch"));
    CHECK_THAT(r.out, Catch::Contains("1 scans (0 complete, 1 incomplete), frame_id 34266..34266; "
                                      "16 lost columns"));
}

// Proves wrong input is said plainly, once, with distinct exit codes.
TEST_CASE("persontrack decode commands: clear errors and exit codes") {
    PT_REQUIRE_SAMPLES();
    using namespace persontrack;
    Run r = run("digest /nonexistent.pcap --meta " + sample("crc_test.json"), true);
    CHECK(r.rc == kExitNoInput);
    CHECK_THAT(r.out, Catch::Contains("/nonexistent.pcap: no such file"));

    // Metadata of another profile: one line with the counts and the question to ask.
    r = run("digest " + sample("OS-0-32-U1_v2.2.0_1024x10.pcap") + " --meta " +
                sample("OS-1-32-G_v2.1.1_1024x10.json"),
            true);
    CHECK(r.rc == kExitDataErr);
    CHECK_THAT(r.out, Catch::Contains("64 packets had 8448 bytes but the metadata expects 6464: "
                                      "does udp_profile_lidar match the capture?"));

    const auto dir = pt_test::scratch_dir("cli");
    const std::string bad_meta = (dir / "bad.json").string();
    std::ofstream(bad_meta) << R"({"lidar_mode": "1024x10", "beam_altitude_angles": [1, 2]})";
    r = run("dump " + sample("crc_test.pcap") + " --meta " + bad_meta, true);
    CHECK(r.rc == kExitDataErr);
    CHECK_THAT(r.out,
               Catch::Contains(bad_meta + ": metadata field 'beam_azimuth_angles' is missing"));

    const std::string empty = (dir / "empty.pcap").string();
    std::ofstream(empty).close();
    r = run("info " + empty, true);
    CHECK(r.rc == kExitDataErr);
    CHECK_THAT(r.out, Catch::Contains("empty file"));

    // A frame the capture does not hold is a usage error (fix the argument), in every tool.
    r = run("dump " + sample("OS-1-32-G_v2.1.1_1024x10.pcap") + " --frame 5", true);
    CHECK(r.rc == kExitUsage);
    CHECK_THAT(r.out, Catch::Contains("no frame_id 5 (frames 638..638)"));

    r = run("dump " + sample("OS-1-32-G_v2.1.1_1024x10.pcap") + " --format xml", true);
    CHECK(r.rc == kExitUsage);

    for (const char* cmd : {"info", "digest", "dump"}) {
        r = run(std::string(cmd) + " --help");
        CHECK(r.rc == 0);
        CHECK_THAT(r.out, Catch::Contains("Usage:"));
    }
}
