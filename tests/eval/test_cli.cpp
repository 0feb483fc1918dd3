// `persontrack replay` and `persontrack eval` as a user runs them: outputs, determinism, and
// the distinct exit codes for bad input.
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "persontrack/exit_codes.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

namespace fs = std::filesystem;
using namespace persontrack;

namespace {

struct RemoveAtExit {
    fs::path dir;
    ~RemoveAtExit() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

int sh(const std::string& cmd) {
    const int status =
        std::system((cmd + " 2>>" + (pt_test::scratch_dir("cli") / "stderr.txt").string()).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// A short baseline capture, simulated once, with its metadata beside it (X.pcap -> X.json).
const fs::path& capture() {
    static fs::path pcap;
    if (!pcap.empty()) return pcap;
    const fs::path dir = pt_test::scratch_dir("cli");
    static const RemoveAtExit cleanup{dir};
    pcap = dir / "walk.pcap";
    const auto yaml = pt_test::source_dir() / "tools" / "scenarios" / "baseline.yaml";
    REQUIRE(fs::exists(yaml));
    sim::Simulator s(sim::load_scenario(yaml.string()), 1);
    sim::write_simulation(s, pcap.string(), (dir / "walk.truth.jsonl").string(),
                          (dir / "walk.json").string(), 40);
    return pcap;
}

}  // namespace

TEST_CASE("cli replay writes one TRACKS line per frame, identically twice - eval scores it") {
    const std::string bin = pt_test::persontrack_bin();
    const fs::path pcap = capture(), dir = pcap.parent_path();
    const auto a = dir / "a.jsonl", b = dir / "b.jsonl";
    REQUIRE(sh(bin + " replay " + pcap.string() + " --zero-latency -q --out " + a.string()) == 0);
    REQUIRE(sh(bin + " replay " + pcap.string() + " --zero-latency -q --rate max --out " +
               b.string()) == 0);
    const std::string text = slurp(a);
    CHECK(text == slurp(b));
    std::istringstream in(text);
    std::string line;
    int lines = 0;
    while (std::getline(in, line)) {
        ++lines;
        CHECK(nlohmann::json::parse(line)["tracks"].is_array());
        CHECK(line.rfind("{\"class\":\"TRACKS\"", 0) == 0);  // class first, as the daemon
    }
    CHECK(lines == 40);  // one per frame, also while the background model is being built

    const auto report = dir / "m.json";
    REQUIRE(sh(bin + " eval --truth " + (dir / "walk.truth.jsonl").string() + " --tracks " +
               a.string() + " --json > " + report.string()) == 0);
    const auto m = nlohmann::json::parse(slurp(report));
    CHECK(m["truth_frames"] == 40);
    CHECK(m["processed_frames"] == 40);
    CHECK(m["frequency"] == 1.0);
}

TEST_CASE("cli replay --preset paper and --set change the pipeline - bad keys are refused") {
    const std::string bin = pt_test::persontrack_bin();
    const fs::path pcap = capture(), dir = pcap.parent_path();
    CHECK(sh(bin + " replay " + pcap.string() + " -q --preset paper --frames 5 --out " +
             (dir / "p.jsonl").string()) == 0);
    const std::string paper = slurp(dir / "p.jsonl");
    CHECK(std::count(paper.begin(), paper.end(), '\n') == 5);
    CHECK(sh(bin + " replay " + pcap.string() +
             " -q --frames 5 --set pipeline.tracker.gate_m=0.6"
             " --out /dev/null") == 0);
    CHECK(sh(bin + " replay " + pcap.string() + " -q --preset nonsense --out /dev/null") ==
          kExitConfig);
    CHECK(sh(bin + " replay " + pcap.string() + " -q --set output.tcp.listen=x --out /dev/null") ==
          kExitUsage);
}

TEST_CASE("cli replay and eval exit codes name the bad input") {
    const std::string bin = pt_test::persontrack_bin();
    const fs::path pcap = capture(), dir = pcap.parent_path();
    CHECK(sh(bin + " replay " + (dir / "absent.pcap").string() + " -q") == kExitNoInput);
    CHECK(sh(bin + " replay " + pcap.string() + " -q --meta " + (dir / "absent.json").string()) ==
          kExitNoInput);
    CHECK(sh(bin + " replay " + pcap.string() + " -q --rate fast") == kExitUsage);
    CHECK(sh(bin + " replay " + pcap.string() + " -q --rate 0") == kExitUsage);
    std::ofstream(dir / "junk.pcap") << "this is not a capture at all, just text";
    CHECK(sh(bin + " replay " + (dir / "junk.pcap").string() + " -q --meta " +
             (dir / "walk.json").string()) == kExitDataErr);
    std::ofstream(dir / "bad.json") << "{\"lidar_mode\": ";
    CHECK(sh(bin + " replay " + pcap.string() + " -q --meta " + (dir / "bad.json").string()) ==
          kExitDataErr);
    CHECK(sh(bin + " replay " + pcap.string() + " -q --out " + (dir / "no/such/dir/x").string()) ==
          kExitCantCreat);

    std::ofstream(dir / "bad.truth.jsonl") << "{\"frame_id\":1,\"persons\":[{\"id\":1}]}\n";
    CHECK(sh(bin + " eval --truth " + (dir / "bad.truth.jsonl").string() + " --tracks " +
             (dir / "bad.truth.jsonl").string()) == kExitDataErr);
    CHECK(sh(bin + " eval --truth " + (dir / "absent").string() + " --tracks x") == kExitNoInput);
    CHECK(sh(bin + " eval --truth " + (dir / "walk.truth.jsonl").string()) == kExitUsage);
}

TEST_CASE("cli eval never scores missing input as perfect", "[cli][eval]") {
    // Proves issue 20 item 4: an empty or STATUS-only tracks file is an error (it printed 100 %
    // and MOTA 1.0), a missing one exit 66, and TRACKS lines without tracks score recall 0
    // against the visible persons of the truth.
    const std::string bin = pt_test::persontrack_bin();
    const fs::path pcap = capture(), dir = pcap.parent_path();
    const std::string truth = (dir / "walk.truth.jsonl").string();
    std::ofstream(dir / "empty.jsonl").close();
    CHECK(sh(bin + " eval --truth " + truth + " --tracks " + (dir / "empty.jsonl").string()) ==
          kExitDataErr);
    std::ofstream(dir / "status.jsonl") << "{\"class\":\"VERSION\",\"proto_major\":1}\n"
                                           "{\"class\":\"STATUS\",\"frames\":0}\n";
    CHECK(sh(bin + " eval --truth " + truth + " --tracks " + (dir / "status.jsonl").string()) ==
          kExitDataErr);
    CHECK(sh(bin + " eval --truth " + truth + " --tracks " + (dir / "absent.jsonl").string()) ==
          kExitNoInput);
    // TRACKS lines of another capture: no frame of the truth is scored, so nothing is.
    std::ofstream(dir / "other.jsonl")
        << "{\"class\":\"TRACKS\",\"frame_id\":60000,\"tracks\":[]}\n";
    CHECK(sh(bin + " eval --truth " + truth + " --tracks " + (dir / "other.jsonl").string()) ==
          kExitDataErr);

    // Every truth frame answered with no track: the persons count, none is found.
    std::ofstream blind(dir / "blind.jsonl");
    std::istringstream lines(slurp(truth));
    std::string line;
    while (std::getline(lines, line))
        blind << "{\"class\":\"TRACKS\",\"frame_id\":" << nlohmann::json::parse(line)["frame_id"]
              << ",\"tracks\":[]}\n";
    blind.close();
    const auto report = dir / "blind-m.json";
    REQUIRE(sh(bin + " eval --truth " + truth + " --tracks " + (dir / "blind.jsonl").string() +
               " --json > " + report.string()) == 0);
    const auto m = nlohmann::json::parse(slurp(report));
    CHECK(m["processed_frames"] == 40);
    CHECK(m["gt_visible"].get<int>() > 20);  // the walker is seen in most frames
    CHECK(m["recall"] == 0.0);
    CHECK(m["mota"].get<double>() <= 0.0);
}
