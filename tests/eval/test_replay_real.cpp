// The offline runner on real Ouster captures: every lidar profile, metadata found beside the
// capture by name, and the frame id the SDK's own digest names for the scan.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "persontrack/daemon/offline_replay.h"
#include "persontrack/perception/params.h"
#include "support/paths.h"

using namespace persontrack;

TEST_CASE("replay real captures of all four lidar profiles into one TRACKS line each") {
    PT_REQUIRE_SAMPLES();
    for (const char* base :
         {"OS-1-32-G_v2.1.1_1024x10", "OS-2-32-U0_v2.0.0_1024x10", "OS-0-32-U1_v2.2.0_1024x10",
          "OS-2-128-U1_v2.3.0_1024x10", "OS-0-128-U1_v2.3.0_1024x10"}) {
        INFO(base);
        const auto dir = pt_test::samples_dir();
        std::ifstream digest(dir / (std::string(base) + "_digest.json"));
        const auto sdk_frame_id =
            std::stoi(nlohmann::json::parse(digest)["scans"][0]["FRAME_ID"].get<std::string>());
        daemon::ReplayOptions o;
        o.pcap_path = (dir / (std::string(base) + ".pcap")).string();  // X.json found beside it
        o.params = perception::preset_params("default");
        std::vector<std::string> lines;
        std::vector<int> frame_ids;
        const auto st = daemon::run_offline_replay(
            o, [&](const perception::FrameResult& r, const std::string& line) {
                lines.push_back(line);
                frame_ids.push_back(r.frame_id);
            });
        CHECK(st.scans == 1);
        CHECK(st.lidar_packets == 64);
        CHECK(st.batcher.lost_columns == 0);
        REQUIRE(lines.size() == 1);
        CHECK(frame_ids[0] == sdk_frame_id);
        const auto j = nlohmann::json::parse(lines[0]);
        CHECK(j["frame_id"] == sdk_frame_id);
        CHECK(j["tracks"].empty());  // one scan only builds the background model
    }
}

TEST_CASE("replay a real lossy capture: the scan with a lost packet is still processed") {
    PT_REQUIRE_SAMPLES();
    daemon::ReplayOptions o;
    o.pcap_path =
        (pt_test::samples_dir() / "fw1.14_lossy" / "OS-1-32-U0_v1.14_512x10_lossy.pcap").string();
    o.params = perception::preset_params("paper");
    int lines = 0;
    const auto st = daemon::run_offline_replay(
        o, [&](const perception::FrameResult&, const std::string&) { ++lines; });
    // 31 packets of one frame (measurement id 48 lost) + 1 of the next: the first scan reaches
    // the pipeline with its 16 lost columns; the capture stops inside the second one.
    CHECK(st.pcap.reassembled == 32);  // IP-fragmented at MTU 1500
    CHECK(st.scans == 1);
    CHECK(lines == 1);
    CHECK(st.batcher.lost_columns == 16);
}

TEST_CASE("replay errors name the file and carry a distinct exit code") {
    PT_REQUIRE_SAMPLES();
    daemon::ReplayOptions o;
    o.pcap_path = (pt_test::samples_dir() / "same_ports_legacy.pcap").string();  // no .json beside
    try {
        daemon::run_offline_replay(o, [](const perception::FrameResult&, const std::string&) {});
        FAIL("no error");
    } catch (const daemon::ReplayError& e) {
        CHECK(e.exit_code == 66);
        CHECK(std::string(e.what()).find("same_ports_legacy.json") != std::string::npos);
    }
}
