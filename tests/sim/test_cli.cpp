// `persontrack sim` and `persontrack render` as a user runs them: files written, the same bytes
// as the library, distinct exit codes and one-line errors for bad input.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <algorithm>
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
    CHECK(past.err.find("--frame 9") != std::string::npos);
}

TEST_CASE("persontrack sim reports bad scenarios with distinct exit codes", "[sim][cli]") {
    const auto dir = pt_test::scratch_dir("sim-cli-bad");
    const auto bad = (dir / "bad.yaml").string();
    std::ofstream(bad) << "duration: 5\nsensor:\n  lidar_mode: 1024x30\n";
    const auto r = run("sim " + bad + " --out " + (dir / "x.pcap").string(), dir);
    CHECK(r.code == kExitDataErr);
    CHECK(r.err.find(bad + ":3: sensor.lidar_mode") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line

    const auto missing = run("sim " + (dir / "none.yaml").string() + " --out x.pcap", dir);
    CHECK(missing.code == kExitNoInput);

    const auto nowrite =
        run("sim " + pt_test::scenario_path("empty") + " --frames 1 --out /nonexistent/dir/x.pcap",
            dir);
    CHECK(nowrite.code == kExitCantCreat);
    CHECK(nowrite.err.find("/nonexistent/dir/x.pcap") != std::string::npos);

    CHECK(run("sim", dir).code == kExitUsage);
}
