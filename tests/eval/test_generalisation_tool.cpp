// tools/evaluate-generalisation end to end on one short generated scene: it runs, its report has
// every breakdown, its totals are the scorer's own for that scene, and bad usage is exit 64.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/paths.h"

namespace {

std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

int tool(const std::string& args, const std::filesystem::path& dir) {
    const std::string cmd = "python3 " +
                            (pt_test::source_dir() / "tools" / "evaluate-generalisation").string() +
                            " --build " + pt_test::binary_dir().string() + " " + args + " >" +
                            (dir / "out.txt").string() + " 2>" + (dir / "err.txt").string();
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST_CASE("evaluate-generalisation scores generated seeds with every breakdown",
          "[eval][generalisation]") {
    if (std::system("python3 -c 'import sys' >/dev/null 2>&1") != 0) PT_SKIP("no python3");
    const auto dir = pt_test::scratch_dir("generalisation");
    // Seed 2: a 32-channel 512x20 hall with persons; 40 frames keep it to seconds.
    REQUIRE(tool("--seeds 2 --frames 40 --no-suite --jobs 1 --work " + (dir / "w").string() +
                     " --out " + (dir / "r.md").string() + " --json " + (dir / "r.json").string(),
                 dir) == 0);
    const std::string md = slurp(dir / "r.md");
    for (const char* part : {"| | seeds |", "range (m)", "points per person", "person height (m)",
                             "speed (m/s)", "sensor model", "lidar mode", "mount tilt deg",
                             "| seeds | random-2 |", "The test half is only run to report"})
        CHECK(md.find(part) != std::string::npos);
    const auto j = nlohmann::json::parse(slurp(dir / "r.json"));
    const auto& scene = j["sets"]["seeds"][0]["metrics"];
    const auto& total = j["aggregate"]["seeds"]["summary"];
    CHECK(total["tp"] == scene["tp"]);
    CHECK(total["fp"] == scene["fp"]);
    CHECK(total["fn"] == scene["fn"]);
    CHECK(j["sets"]["seeds"][0]["facts"]["model"] == "OS-0-32");
    // The written scene is kept; the capture is not.
    CHECK(std::filesystem::exists(dir / "w" / "random-2.yaml"));
    CHECK(!std::filesystem::exists(dir / "w" / "random-2.pcap"));
    CHECK(tool("--seeds 9-3", dir) == 64);
    CHECK(tool("--jobs 0 --no-suite --seeds 1", dir) == 64);
}
