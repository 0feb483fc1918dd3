// Soak: persontrackd replaying a capture in a loop as fast as it can, read over TCP; resident
// memory and open descriptors stay flat after warm-up and track ids are never reused.
// PT_SOAK_FRAMES sets the length (default 3000; tools/soak runs 36,000, an hour of sensor time).
#include <catch2/catch.hpp>
#include <cstdio>
#include <map>

#include "reliability/daemon_harness.h"

using nlohmann::json;

namespace {

int soak_frames() {
    const char* e = std::getenv("PT_SOAK_FRAMES");
    return e && std::atoi(e) > 0 ? std::atoi(e) : 3000;
}

}  // namespace

TEST_CASE(
    "persontrackd soak: looped replay at max rate keeps RSS and fds flat, never reuses a "
    "track id",
    "[soak][daemon]") {
    // Proves no slow leak (memory, descriptors: the capture is reopened every loop) and that
    // track ids only grow across loops, tracker resets and dropped scans. Re-identification is
    // off: by design it gives a walker who comes back (here: the loop's start) the id they had,
    // which seen from the stream cannot be told from an id handed to a new track.
    const int frames = soak_frames();
    const int warmup = std::min(1000, frames / 3);
    const auto& cap = pt_rel::sim_capture("demo-512x10", "512x10", 40);
    const auto dir = pt_test::scratch_dir("soak");
    pt_test::Child daemon(
        pt_rel::daemon_args(cap.meta,
                            {"--replay", cap.pcap, "--rate", "max", "--loop", "--set",
                             "output.tcp.queue_lines=8192", "--set", "output.status_interval_s=1",
                             "--set", "pipeline.tracker.revive_s=0"}),
        (dir / "daemon.log").string(), pt_rel::child_env());
    const int tcp = daemon.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 20);
    REQUIRE(tcp > 0);
    pt_test::LineClient client(static_cast<uint16_t>(tcp));
    REQUIRE(client.connected());
    client.set_timeout(10.0);

    int seen = 0, errors = 0;
    long rss_warm = -1, rss_max = -1, rss_end = -1;
    int fds_warm = -1, fds_max = -1, fds_end = -1;
    uint32_t max_id = 0, max_id_warm = 0;
    int id_reuses = 0, new_ids = 0;
    std::map<uint32_t, int> last_seen;  // id -> TRACKS line index it was last in
    std::string line;
    const auto t0 = std::chrono::steady_clock::now();
    while (seen < frames && client.read_line(line)) {
        if (line.rfind(R"({"class":"ERROR")", 0) == 0) ++errors;
        if (line.rfind(R"({"class":"TRACKS")", 0) != 0) continue;
        const json j = json::parse(line);
        for (const auto& t : j["tracks"]) {
            const uint32_t id = t["id"];
            auto it = last_seen.find(id);
            if (it == last_seen.end()) {
                max_id = std::max(max_id, id);
                ++new_ids;
                last_seen[id] = seen;
            } else {
                // A track missing from 30 frames in a row is dead (20 missed scans kill it):
                // the same id again is a reuse.
                id_reuses += seen - it->second > 30;
                it->second = seen;
            }
        }
        ++seen;
        if (seen % 250 == 0 || seen == warmup || seen == frames) {
            const long rss = daemon.rss_kb();
            const int fds = pt_rel::fd_count(daemon.pid());
            if (seen == warmup) rss_warm = rss, fds_warm = fds, max_id_warm = max_id;
            if (seen > warmup) rss_max = std::max(rss_max, rss), fds_max = std::max(fds_max, fds);
            if (seen == frames) rss_end = rss, fds_end = fds;
        }
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    daemon.signal(SIGTERM);
    const int code = daemon.wait(5);
    std::printf(
        "soak: %d frames in %.1f s (%.0f frames/s); RSS after warm-up %ld kB, max %ld kB, "
        "end %ld kB (growth %ld kB); fds %d -> max %d, end %d; %d track ids (max id %u "
        "at warm-up, %u at end), %d reused; %d ERROR lines\n",
        seen, secs, seen / std::max(secs, 1e-9), rss_warm, rss_max, rss_end, rss_max - rss_warm,
        fds_warm, fds_max, fds_end, new_ids, max_id_warm, max_id, id_reuses, errors);
    REQUIRE(seen == frames);
    CHECK(errors == 0);  // the reader never lost lines (so every processed frame was seen)
    CHECK(rss_warm > 0);
    CHECK(rss_max - rss_warm < 5 * 1024);  // kB
    CHECK(fds_warm > 0);
    CHECK(fds_max == fds_warm);
    CHECK(id_reuses == 0);
    CHECK(new_ids > 2);           // the walker got new tracks loop after loop
    CHECK(max_id > max_id_warm);  // ids kept increasing after warm-up
    CHECK(code == 0);
}
