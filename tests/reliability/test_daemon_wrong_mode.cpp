// persontrackd given metadata for another lidar mode than the sensor sends, with packets of the
// same size (same profile and channels: nothing fails to parse): it must say so once, count the
// scans it does not process, and track normally as soon as the stream fits the metadata.
#include <catch2/catch.hpp>

#include "reliability/daemon_harness.h"

using nlohmann::json;

namespace {

struct ModeRun {
    pt_rel::Stream wrong, right;  // what the client saw during each stream
    int error_lines_in_log = 0;
    int exit_code = -1;
};

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

// The daemon runs with right's metadata; wrong is sent first, then right.
ModeRun run_modes(const pt_rel::SimCapture& wrong, const pt_rel::SimCapture& right,
                  const std::string& name) {
    const auto dir = pt_test::scratch_dir(name);
    pt_test::Child daemon(pt_rel::daemon_args(right.meta), (dir / "daemon.log").string(),
                          pt_rel::child_env());
    const pt_rel::Ports ports = pt_rel::wait_ports(daemon);
    REQUIRE(ports.tcp > 0);
    pt_test::LineClient client(static_cast<uint16_t>(ports.tcp));
    REQUIRE(client.connected());
    auto send = [&](const pt_rel::SimCapture& cap, pt_rel::Stream& seen) {
        pt_test::Child sender(
            {pt_test::persontrack_bin(), "sensor-replay", cap.pcap, "--dest", "127.0.0.1",
             "--lidar-port", std::to_string(ports.lidar), "--imu-port", std::to_string(ports.imu),
             "--rate", std::to_string(pt_rel::kSendRate)},
            (dir / "sender.log").string());
        pt_rel::read_stream(client, seen, 60,
                            [&](const pt_rel::Stream&) { return sender.wait(0) >= 0; });
        CHECK(sender.wait(10) == 0);
        // Two more STATUS periods so the counters include the stream's end.
        pt_rel::read_stream(client, seen, 5, [](const pt_rel::Stream&) { return true; });
        pt_rel::read_stream(client, seen, 5, [](const pt_rel::Stream&) { return true; });
    };
    ModeRun run;
    send(wrong, run.wrong);
    CHECK(daemon.running());
    send(right, run.right);
    CHECK(daemon.running());
    daemon.signal(SIGTERM);
    run.exit_code = daemon.wait(5);
    run.error_lines_in_log = count(daemon.log(), "lidar mode mismatch");
    INFO(daemon.log());
    return run;
}

// The run's verdict, shared by both directions.
void check_run(const ModeRun& run, const pt_rel::SimCapture& right, const std::string& right_mode,
               const std::string& says) {
    REQUIRE(run.wrong.last_status.is_object());
    REQUIRE(run.right.last_status.is_object());
    INFO("wrong-stream status " << run.wrong.last_status.dump());
    INFO("right-stream status " << run.right.last_status.dump());
    // Once, on the stream and in the log.
    REQUIRE(run.wrong.errors.size() == 1u);
    const std::string msg = run.wrong.errors[0]["message"];
    CHECK(msg.find("lidar mode mismatch") != std::string::npos);
    CHECK(msg.find(says) != std::string::npos);
    CHECK(msg.find("(metadata: " + right_mode + ")") != std::string::npos);
    // (A slow start of the second sender may first bring a "no data from the sensor" ERROR.)
    for (const auto& e : run.right.errors)
        CHECK(e["message"].get<std::string>().find("lidar mode mismatch") == std::string::npos);
    CHECK(run.error_lines_in_log == 1);
    // Counted: the wrong stream's scans were not processed (at most the few it took to tell).
    const auto dropped = run.wrong.last_status["scans_mode_mismatch"].get<int>();
    CHECK(dropped >= 20);
    CHECK(run.wrong.tracks_lines <= 3);
    // Recovery: every frame of the right stream but the first is processed (the first may
    // still carry the last wrong frame's verdict), and tracks are found.
    CHECK(run.right.last_status["scans_mode_mismatch"].get<int>() <= dropped + 1);
    // Under sanitizers the slowed worker may skip scans (newest wins): counted ones only.
    const int skipped = run.right.last_status["scans_dropped"].get<int>() -
                        run.wrong.last_status["scans_dropped"].get<int>();
    if (!pt_rel::kSanitized) CHECK(skipped == 0);
    CHECK(static_cast<int>(run.right.tracks.size()) + skipped >= right.frames - 1);
    int with_tracks = 0;
    for (const auto& [fid, j] : run.right.tracks) with_tracks += !j["tracks"].empty();
    CHECK(with_tracks > 0);
    CHECK(run.exit_code == 0);
}

}  // namespace

TEST_CASE("persontrackd with 2048x10 metadata for a 1024x10 stream says so once and recovers",
          "[faults][daemon]") {
    // Proves the narrower-stream case: same packet size, half the columns; reported after 3
    // scans, those scans are not tracked, and the right stream is tracked right away.
    const auto& wrong = pt_rel::sim_capture("demo-512x10", "1024x10", 30);
    const auto& right = pt_rel::sim_capture("demo-512x10", "2048x10", 30);
    check_run(run_modes(wrong, right, "mode-narrow"), right, "2048x10", "narrower mode");
}

TEST_CASE("persontrackd with 1024x10 metadata for a 2048x10 stream says so once and recovers",
          "[faults][daemon]") {
    // Proves the wider-stream case: measurement ids past the metadata's width, reported on the
    // second scan; the half-rotation scans are not tracked, the right stream is.
    const auto& wrong = pt_rel::sim_capture("demo-512x10", "2048x10", 30);
    const auto& right = pt_rel::sim_capture("demo-512x10", "1024x10", 30);
    check_run(run_modes(wrong, right, "mode-wide"), right, "1024x10", "wider mode");
}
