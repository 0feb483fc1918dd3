// `persontrack sim` and `persontrack render` as a user runs them: files written, the same bytes
// as the library, distinct exit codes and one-line errors for bad input.
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "persontrack/exit_codes.h"
#include "persontrack/sim/simulator.h"
#include "sim_support.h"

using namespace persontrack;

namespace {

struct Result {
    int code = -1;
    std::string err;
};

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

Result run(const std::string& args, const std::filesystem::path& dir) {
    const std::string err = (dir / "stderr.txt").string();
    const int st = std::system((pt_test::persontrack_bin() + " " + args + " 2>" + err).c_str());
    Result r;
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.err = slurp(err);
    return r;
}

}  // namespace

TEST_CASE("persontrack sim writes pcap, truth and metadata like the library", "[sim][cli]") {
    const auto dir = pt_test::scratch_dir("sim-cli");
    const std::string base = (dir / "b").string();
    const auto r =
        run("sim " + pt_test::scenario_path("baseline") + " --out " + base + ".pcap --truth " +
                base + ".truth.jsonl --meta-out " + base + ".json --frames 3 --seed 4",
            dir);
    REQUIRE(r.code == kExitOk);
    CHECK(r.err.find("3 frames") != std::string::npos);
    sim::Simulator s(pt_test::scenario("baseline"), 4);
    sim::write_simulation(s, base + "-lib.pcap", base + "-lib.truth.jsonl", "", 3);
    CHECK(slurp(base + ".pcap") == slurp(base + "-lib.pcap"));
    CHECK(slurp(base + ".truth.jsonl") == slurp(base + "-lib.truth.jsonl"));
    CHECK(slurp(base + ".json").find("\"lidar_mode\": \"1024x10\"") != std::string::npos);

    // Render frame 1 of it with its truth.
    const auto png = (dir / "f.png").string();
    REQUIRE(
        run("render " + base + ".pcap --truth " + base + ".truth.jsonl --frame 1 --out " + png, dir)
            .code == kExitOk);
    const std::string bytes = slurp(png);
    REQUIRE(bytes.size() > 1000);
    CHECK(bytes.compare(1, 3, "PNG") == 0);
    const auto past = run("render " + base + ".pcap --frame 9 --out " + png, dir);
    CHECK(past.code == kExitUsage);
    // The same text as dump for a frame the capture does not hold (docs/cli.md).
    CHECK(past.err.find("no frame_id 9 (frames 0..2)") != std::string::npos);
}

TEST_CASE("persontrack dump of a simulated frame gives back the hit points", "[sim][cli]") {
    // The round trip through the user-facing tools: sim -> pcap -> dump (csv).
    const auto dir = pt_test::scratch_dir("sim-cli-dump");
    const std::string base = (dir / "n").string();
    REQUIRE(run("sim " + pt_test::scenario_path("near-sensor") + " --frames 2 --out " + base +
                    ".pcap --meta-out " + base + ".json",
                dir)
                .code == kExitOk);
    sim::Simulator s(pt_test::scenario("near-sensor"), 1);
    sim::SimFrame f;
    s.frame(1, f);
    const int w = s.info().columns_per_frame;
    const auto& shift = s.info().pixel_shift_by_row;
    for (const bool destagger : {false, true}) {
        INFO("destagger " << destagger);
        const std::string csv = (dir / "f.csv").string();
        REQUIRE(run("dump " + base + ".pcap --frame 1 --format csv" +
                        (destagger ? " --destagger" : "") + " > " + csv,
                    dir)
                    .code == kExitOk);
        std::ifstream in(csv);
        std::string line;
        std::getline(in, line);
        CHECK(line == "row,col,range_mm,reflectivity,signal,near_ir,x,y,z");
        int rows = 0, bad = 0, returns = 0, close = 0;
        while (std::getline(in, line)) {
            int r, c;
            unsigned range, refl, sig, nir;
            double x, y, z;
            ++rows;
            if (std::sscanf(line.c_str(), "%d,%d,%u,%u,%u,%u,%lf,%lf,%lf", &r, &c, &range, &refl,
                            &sig, &nir, &x, &y, &z) != 9 ||
                r < 0 || r >= 32 || c < 0 || c >= w) {
                ++bad;
                continue;
            }
            // Destaggered column c holds staggered column c - shift[row].
            const int sc = destagger ? ((c - shift[size_t(r)]) % w + w) % w : c;
            const size_t i = size_t(r) * w + sc;
            bad += range != f.scan.range[i] || refl != f.scan.reflectivity[i];
            if (!range) continue;
            ++returns;
            const double e = std::hypot(x - f.hit_xyz[3 * i], y - f.hit_xyz[3 * i + 1],
                                        z - f.hit_xyz[3 * i + 2]);
            close += e < 0.06;  // about 5 sigma of the range noise
        }
        CHECK(bad == 0);
        CHECK(rows == 32 * w);
        CHECK(returns > 20000);
        CHECK(close == returns);
    }
}

TEST_CASE("persontrack sim reports bad scenarios with distinct exit codes", "[sim][cli]") {
    const auto dir = pt_test::scratch_dir("sim-cli-bad");
    const auto bad = (dir / "bad.yaml").string();
    std::ofstream(bad) << "duration: 5\nsensor:\n  lidar_mode: 1024x30\n";
    const auto r = run("sim " + bad + " --out " + (dir / "x.pcap").string(), dir);
    CHECK(r.code == kExitDataErr);
    CHECK(r.err.find(bad + ":3:15: sensor.lidar_mode") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line

    // A script mistake is found when the timeline is built: still one line, the file named once.
    std::ofstream(bad) << "duration: 5\npersons:\n  - id: 1\n    start: [3, 3]\n    script:\n"
                          "      - place: box9\n";
    const auto script = run("sim " + bad + " --out " + (dir / "x.pcap").string(), dir);
    CHECK(script.code == kExitDataErr);
    CHECK(script.err == "persontrack sim: " + bad + ":6:9: script: unknown prop 'box9'\n");

    const auto missing = run("sim " + (dir / "none.yaml").string() + " --out x.pcap", dir);
    CHECK(missing.code == kExitNoInput);

    const auto nowrite =
        run("sim " + pt_test::scenario_path("empty") + " --frames 1 --out /nonexistent/dir/x.pcap",
            dir);
    CHECK(nowrite.code == kExitCantCreat);
    CHECK(nowrite.err.find("/nonexistent/dir/x.pcap") != std::string::npos);

    CHECK(run("sim", dir).code == kExitUsage);
}
