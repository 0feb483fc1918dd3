// The live view against a real persontrackd replaying the simulated demo walk (site frame,
// zones): the page, /metrics read by Prometheus's own promtool, 404/400/405 counted, WebSocket
// frames equal to the TRACKS lines of the same scan, at most max_fps frames a viewer, max_clients
// enforced (503, counted in STATUS), and a viewer that never reads slowing nobody.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "support/paths.h"
#include "support/zones_walk.h"
#include "web/web_client.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Daemon {
    pt_test::Child child;
    int tcp = -1, http = -1;
    Daemon(const std::string& name, std::vector<std::string> extra)
        : child(args(std::move(extra)),
                (pt_test::scratch_dir("live-view") / (name + ".log")).string()) {
        tcp = child.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 30);
        http = child.wait_log_int(R"(live view on http://\S+ \(port (\d+)\))", 30);
    }
    static std::vector<std::string> args(std::vector<std::string> extra) {
        std::vector<std::string> a = {"--set", "output.http.listen=127.0.0.1:0",
                                      "--set", "zones.state_file=",
                                      "--set", "zones.history_db="};
        a.insert(a.end(), extra.begin(), extra.end());
        return pt_test::zones_walk_args(a);
    }
};

// One sample's value from Prometheus text ("name{labels} value"), NaN when absent.
double metric(const std::string& text, const std::string& name_and_labels) {
    const std::string key = name_and_labels + " ";
    size_t at = text.find("\n" + key);
    if (at == std::string::npos) return std::nan("");
    return std::stod(text.substr(at + 1 + key.size()));
}

// promtool's verdict on the text (exit code; -1 when promtool is not installed).
int promtool_check(const std::string& text, std::string& said) {
    if (std::system("command -v promtool >/dev/null 2>&1") != 0) return -1;
    const fs::path file = pt_test::scratch_dir("live-view") / "metrics.txt";
    std::ofstream(file) << text;
    const std::string cmd = "promtool check metrics < " + file.string() + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    char buf[512];
    while (p && fgets(buf, sizeof buf, p)) said += buf;
    const int rc = p ? pclose(p) : -1;
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Reads TRACKS lines until one of `frame_id` (the scan a WebSocket frame came from).
std::optional<json> tracks_of(pt_test::LineClient& c, uint32_t frame_id) {
    std::string line;
    for (int i = 0; i < 2000 && c.read_line(line); ++i) {
        json j = json::parse(line, nullptr, false);
        if (j.is_object() && j["class"] == "TRACKS" && j["frame_id"] == frame_id) return j;
    }
    return std::nullopt;
}

}  // namespace

TEST_CASE("live view: the page, /metrics by promtool, 404, 400, 405, all counted",
          "[web][daemon]") {
    Daemon d("http", {"--set", "output.status_interval_s=0.2"});
    REQUIRE(d.http > 0);
    const auto port = static_cast<uint16_t>(d.http);

    // One self-contained page: the canvas and script inline, nothing loaded from elsewhere.
    const pt_test::HttpReply page = pt_test::http_get(port, "/");
    REQUIRE(page.status == 200);
    CHECK(page.content_type == "text/html; charset=utf-8");
    CHECK(page.body.find("<canvas") != std::string::npos);
    CHECK(page.body.find("window.ptState") != std::string::npos);
    CHECK_FALSE(std::regex_search(page.body, std::regex(R"((src|href)\s*=\s*["']?(https?:)?//)")));
    CHECK(page.policy.find("default-src 'none'") != std::string::npos);

    CHECK(pt_test::http_get(port, "/nope").status == 404);
    CHECK(pt_test::http_get(port, "/", pt_test::http::verb::post).status == 405);
    {
        pt_test::RawClient raw(port);
        REQUIRE(raw.send("NOT HTTP AT ALL\r\n\r\n"));
        CHECK(raw.read_until("\r\n\r\n").rfind("HTTP/1.1 400", 0) == 0);
    }

    // The counters move once scans went through; histograms and zones are in.
    std::string text;
    for (int i = 0; i < 100; ++i) {
        text = pt_test::http_get(port, "/metrics").body;
        if (metric(text, "persontrack_pipeline_seconds_count") > 20 &&
            metric(text, "persontrack_frames_processed_total") > 20)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    INFO(text);
    CHECK(metric(text, "persontrack_frames_processed_total") > 20);
    CHECK(metric(text, "persontrack_pipeline_seconds_count") > 20);
    CHECK(metric(text, "persontrack_pipeline_seconds_bucket{le=\"+Inf\"}") ==
          metric(text, "persontrack_pipeline_seconds_count"));
    CHECK(metric(text, "persontrack_stage_seconds_count{stage=\"tracking\"}") > 20);
    CHECK(metric(text, "persontrack_stage_seconds_count{stage=\"view_motion\"}") > 20);
    CHECK(metric(text, "persontrack_zone_occupancy{zone=\"south\",kind=\"count\"}") >= 0);
    CHECK(metric(text, "persontrack_zone_entries_total{zone=\"aisle\",kind=\"line\"}") >= 0);
    CHECK(metric(text, "persontrack_http_not_found_total") == 1);
    CHECK(metric(text, "persontrack_http_bad_requests_total") == 2);  // the 405 and the 400
    CHECK(metric(text, "persontrack_http_requests_total") >= 4);

    std::string said;
    const int rc = promtool_check(text, said);
    if (rc < 0) PT_SKIP("promtool (Debian's prometheus package) is not installed");
    INFO(said);
    CHECK(rc == 0);
}

TEST_CASE("live view: each WebSocket frame holds the TRACKS of its scan, at most max_fps",
          "[web][daemon]") {
    Daemon d("frames", {"--set", "output.http.max_fps=4"});
    REQUIRE(d.http > 0);
    pt_test::LineClient stream(static_cast<uint16_t>(d.tcp));
    REQUIRE(stream.connected());
    pt_test::Viewer viewer(static_cast<uint16_t>(d.http));
    REQUIRE(viewer.open());
    CHECK(viewer.write("{\"reload\":true}"));  // read-only: discarded, counted

    int with_tracks = 0, frames = 0;
    bool labels_seen[5] = {};
    const auto t0 = std::chrono::steady_clock::now();
    while (with_tracks < 8 && frames < 400) {
        const auto text = viewer.read();
        REQUIRE(text);
        const json f = json::parse(*text);
        ++frames;
        REQUIRE(f["class"] == "FRAME");
        CHECK(f["sensor"]["mode"] == "512x10");
        REQUIRE(f["zones"].size() == 2);
        CHECK(f["zones"][1]["name"] == "south");
        const auto& p = f["points"];
        REQUIRE(p.size() % 3 == 0);
        for (size_t i = 2; i < p.size(); i += 3) labels_seen[p[i].get<int>() % 5] = true;
        const auto line = tracks_of(stream, f["frame_id"].get<uint32_t>());
        REQUIRE(line);
        // The same tracks as the TRACKS line of that scan: ids and positions (site frame).
        REQUIRE(f["tracks"].size() == (*line)["tracks"].size());
        for (size_t i = 0; i < f["tracks"].size(); ++i) {
            const json& a = f["tracks"][i];
            const json& b = (*line)["tracks"][i];
            CHECK(a["id"] == b["id"]);
            CHECK(std::abs(a["x"].get<double>() - b["x"].get<double>()) < 0.002);
            CHECK(std::abs(a["y"].get<double>() - b["y"].get<double>()) < 0.002);
            CHECK(a["trail"].size() >= 1);
        }
        if (!f["tracks"].empty()) ++with_tracks;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(with_tracks == 8);
    // Labelled points: the static scene, and moving or person points (the walker). (Ground is
    // labelled only where the pipeline voxelized: the first scan, moving points near the floor.)
    CHECK(labels_seen[1]);
    CHECK((labels_seen[2] || labels_seen[3]));
    CHECK_FALSE(labels_seen[0]);  // no unlabelled point is sent
    // max_fps 4: never more than 4 frames a second reach one viewer (+1 for the first at once).
    CHECK(frames <= 4 * seconds + 2);

    const std::string text = pt_test::http_get(static_cast<uint16_t>(d.http), "/metrics").body;
    CHECK(metric(text, "persontrack_http_messages_ignored_total") >= 1);
}

TEST_CASE("live view: over output.http.max_clients a viewer gets 503, counted in STATUS",
          "[web][daemon]") {
    Daemon d("max-clients",
             {"--set", "output.http.max_clients=2", "--set", "output.status_interval_s=0.2"});
    REQUIRE(d.http > 0);
    const auto port = static_cast<uint16_t>(d.http);
    pt_test::Viewer a(port), b(port);
    REQUIRE(a.open());
    REQUIRE(b.open());
    pt_test::Viewer c(port);
    CHECK_FALSE(c.open());
    CHECK(c.handshake_status() == 503);
    CHECK(a.read());  // the two admitted still get frames
    CHECK(b.read());

    pt_test::LineClient stream(static_cast<uint16_t>(d.tcp));
    std::string line;
    json http;
    for (int i = 0; i < 2000 && stream.read_line(line); ++i) {
        const json j = json::parse(line, nullptr, false);
        if (j.is_object() && j["class"] == "STATUS" && j.contains("http")) {
            http = j["http"];
            if (http["refused"] == 1) break;
        }
    }
    INFO(http.dump());
    CHECK(http["refused"] == 1);
    CHECK(http["viewers"] == 2);
}

TEST_CASE("live view: a viewer that never reads slows neither the daemon nor other viewers",
          "[web][daemon]") {
    // Replayed at 3x (30 scans a second, 30 frames a viewer) so the 200 frames read take ~7 s,
    // not 20: what is proven is counted in frames, not in seconds.
    Daemon d("slow", {"--rate", "3", "--set", "output.http.max_fps=30", "--set",
                      "output.status_interval_s=0.5"});
    REQUIRE(d.http > 0);
    const auto port = static_cast<uint16_t>(d.http);
    // Handshake, then never a read again, with a receive buffer as small as the kernel allows.
    pt_test::RawClient stuck(port, 2048);
    REQUIRE(stuck.send(pt_test::kUpgrade));
    REQUIRE(stuck.read_until("\r\n\r\n").rfind("HTTP/1.1 101", 0) == 0);
    pt_test::Viewer good(port);
    REQUIRE(good.open());

    // Until the stuck viewer has missed frames (its socket is full) the good one keeps reading.
    size_t largest = 0;
    int good_frames = 0;
    std::string text;
    for (int i = 0; i < 3000; ++i) {
        const auto f = good.read();
        REQUIRE(f);
        largest = std::max(largest, f->size());
        if (++good_frames % 10 != 0) continue;
        text = pt_test::http_get(port, "/metrics").body;
        if (metric(text, "persontrack_http_frames_skipped_total") > 20 && good_frames >= 100) break;
    }
    INFO(text);
    CHECK(metric(text, "persontrack_http_frames_skipped_total") > 20);
    CHECK(good_frames >= 100);  // the other viewer got its frames all along
    // Nothing queues up: at most a frame on the wire and one waiting, per viewer.
    CHECK(metric(text, "persontrack_http_queued_bytes_max") <= 2.0 * 2 * largest * 1.5);
    const double processed = metric(text, "persontrack_frames_processed_total");
    for (int i = 0; i < 100 && good.read(); ++i) {
    }
    text = pt_test::http_get(port, "/metrics").body;
    CHECK(metric(text, "persontrack_frames_processed_total") > processed);
}
