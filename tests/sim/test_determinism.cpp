// Same scenario file + seed = byte-identical capture and truth; another seed changes the noise
// but not what happened; frames can be made in any order.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "persontrack/sim/simulator.h"
#include "sim_support.h"

using namespace persontrack;

namespace {

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

TEST_CASE("same file and seed give byte-identical pcap, truth and metadata", "[sim][determinism]") {
    const auto dir = pt_test::scratch_dir("sim-determinism");
    std::string pcap[3], truth[3];
    const uint64_t seeds[3] = {7, 7, 8};
    for (int k = 0; k < 3; ++k) {
        sim::Simulator s(pt_test::scenario("two-persons"), seeds[k]);
        const auto base = (dir / ("run" + std::to_string(k))).string();
        sim::write_simulation(s, base + ".pcap", base + ".truth.jsonl", base + ".json", 4);
        pcap[k] = slurp(base + ".pcap");
        truth[k] = slurp(base + ".truth.jsonl");
        REQUIRE(pcap[k].size() > 4 * 64 * 6464);
    }
    CHECK(pcap[0] == pcap[1]);
    CHECK(truth[0] == truth[1]);
    CHECK(pcap[0] != pcap[2]);  // other noise
    // Truth positions do not depend on the noise seed; only the point counts may.
    auto strip_points = [](std::string s) {
        std::string out;
        std::istringstream in(s);
        std::string line;
        while (std::getline(in, line)) {
            auto t = sim::parse_truth_line(line);
            for (auto& p : t.persons) p.points = 0, p.visible = false;
            out += sim::truth_line(t) + "\n";
        }
        return out;
    };
    CHECK(strip_points(truth[0]) == strip_points(truth[2]));
}

TEST_CASE("frames are independent of the order they are made in", "[sim][determinism]") {
    sim::Simulator a(pt_test::scenario("baseline"), 5), b(pt_test::scenario("baseline"), 5);
    sim::SimFrame fa, fb;
    a.frame(7, fa);
    b.frame(3, fb);
    b.frame(100, fb);
    b.frame(7, fb);
    CHECK(fa.scan.range == fb.scan.range);
    CHECK(fa.scan.signal == fb.scan.signal);
    CHECK(sim::truth_line(fa.truth) == sim::truth_line(fb.truth));
}

TEST_CASE("truth lines have the documented fields and read back", "[sim][truth]") {
    sim::Simulator s(pt_test::scenario("non-person"), 1);
    sim::SimFrame f;
    s.frame(250, f);
    const std::string line = sim::truth_line(f.truth);
    for (const char* key : {"\"frame_id\":250", "\"sensor_time_ns\":\"125000000000\"",
                            "\"persons\":[{\"id\":1,", "\"movers\":[{\"id\":101,\"kind\":\"cart\"",
                            "\"heading\":", "\"pose\":", "\"points\":", "\"visible\":"})
        CHECK(line.find(key) != std::string::npos);
    const auto back = sim::parse_truth_line(line);
    CHECK(back.frame_id == f.truth.frame_id);
    CHECK(back.persons.size() == 1);
    CHECK(back.movers.at(0).kind == "cart");
    CHECK(back.persons[0].x == Approx(f.truth.persons[0].x).margin(0.0006));
    CHECK(sim::truth_line(back) == line);
}
