// persontrackd SIGHUP: the config file is re-read and its pipeline and output settings applied
// to the running daemon, keeping its tracks and TCP clients; a bad file is logged and ignored.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/line_client.h"
#include "daemon/process.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using nlohmann::json;

namespace {

struct Stream {
    std::vector<json> tracks;  // TRACKS lines in order
    std::vector<json> status;  // STATUS lines in order
    std::vector<std::string> tracks_text;
};

// Reads lines until stop(stream) or timeout_s; false on a closed or silent connection.
template <class Stop>
bool read_until(pt_test::LineClient& c, Stream& s, Stop stop, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::string line;
    while (std::chrono::steady_clock::now() < end) {
        if (!c.read_line(line)) return false;
        const json j = json::parse(line);
        if (j["class"] == "TRACKS") {
            s.tracks.push_back(j);
            s.tracks_text.push_back(line);
        }
        if (j["class"] == "STATUS") s.status.push_back(j);
        if (stop(s)) return true;
    }
    return false;
}

const json* track_of(const json& tracks_line, int id) {
    for (const auto& t : tracks_line["tracks"])
        if (t["id"] == id) return &t;
    return nullptr;
}

double speed(const json& t) { return std::hypot(t["vx"].get<double>(), t["vy"].get<double>()); }

// Seconds between the host times of two STATUS lines ("...T08:36:17.123Z").
double seconds_between(const json& a, const json& b) {
    auto secs = [](const std::string& iso) {
        return std::stod(iso.substr(17, 6)) + 60 * std::stod(iso.substr(14, 2)) +
               3600 * std::stod(iso.substr(11, 2));
    };
    return secs(b["time"]) - secs(a["time"]);
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<std::string> tracks_lines_of(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);)
        if (line.rfind(R"({"class":"TRACKS")", 0) == 0) out.push_back(line);
    return out;
}

}  // namespace

TEST_CASE("persontrackd SIGHUP: new pipeline and output settings, same tracks and clients",
          "[daemon][reload]") {
    // Proves reload end to end: after SIGHUP the TCP client keeps its connection and every
    // frame, the walker keeps its track id and age (no reset), the new pipeline value is in
    // force (frame_period_s doubled -> reported speed halves), the new output settings too
    // (STATUS every 0.2 s, a file sink with the very lines the client gets); a bad file on a
    // second SIGHUP is logged with FILE:LINE:COL and the running settings stay.
    const auto dir = pt_test::scratch_dir("reload");
    const std::string pcap = (dir / "walk.pcap").string(), meta = (dir / "walk.json").string();
    {
        persontrack::sim::Simulator sim(
            persontrack::sim::load_scenario(
                (pt_test::source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string()),
            1);
        persontrack::sim::write_simulation(sim, pcap, "", meta, 120);
    }
    const std::string cfg = (dir / "persontrack.yaml").string();
    const std::string sink = (dir / "after.jsonl").string();
    const std::string base = "sensor:\n  metadata: " + meta +
                             "\nlog:\n  level: info\noutput:\n  tcp:\n    listen: "
                             "\"127.0.0.1:0\"\n";
    write_file(cfg, base + "  status_interval_s: 1.0\n");
    pt_test::Child d({pt_test::persontrackd_bin(), "--config", cfg, "--replay", pcap},
                     (dir / "d.log").string());
    const int port = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 10);
    REQUIRE(port > 0);
    pt_test::LineClient client(static_cast<uint16_t>(port));
    std::string line;
    REQUIRE(client.read_line(line));  // VERSION

    // Before: a confirmed walker seen for a while.
    Stream before;
    int id = -1;
    REQUIRE(read_until(
        client, before,
        [&](const Stream& s) {
            for (const auto& t : s.tracks.back()["tracks"])
                if (t["state"] == "confirmed" && t["age"].get<int>() >= 12) id = t["id"];
            return id >= 0;
        },
        10));
    const json last_before = *track_of(before.tracks.back(), id);
    // Mean reported speed of the walker over the last n frames of a stretch.
    auto mean_speed = [&](const std::vector<json>& frames, size_t n) {
        double sum = 0;
        size_t count = 0;
        for (size_t k = frames.size() > n ? frames.size() - n : 0; k < frames.size(); ++k)
            if (const json* t = track_of(frames[k], id)) {
                sum += speed(*t);
                ++count;
            }
        return count ? sum / count : 0.0;
    };
    const double speed_before = mean_speed(before.tracks, 8);

    write_file(cfg, base + "  status_interval_s: 0.2\n  file:\n    path: " + sink +
                        "\npipeline:\n  frame_period_s: 0.2\n");
    d.signal(SIGHUP);
    REQUIRE(d.wait_log("reloaded " + cfg + " (pipeline and output settings", 5));
    Stream after;
    REQUIRE(read_until(
        client, after, [](const Stream& s) { return s.status.size() >= 6; }, 10));

    // The stream never broke: frame ids run on, the walker keeps its id, its age only grows.
    // A scan may be skipped when the worker falls behind (newest wins, slow sanitizer builds);
    // every gap must then be one STATUS counts in frames_skipped, none lost to the reload.
    std::vector<json> all = before.tracks;
    all.insert(all.end(), after.tracks.begin(), after.tracks.end());
    int gaps = 0;
    for (size_t k = 1; k < all.size(); ++k) {
        const int step = all[k]["frame_id"].get<int>() - all[k - 1]["frame_id"].get<int>();
        CHECK(step >= 1);
        gaps += step - 1;
    }
    Stream tail;
    REQUIRE(read_until(
        client, tail, [](const Stream& s) { return !s.status.empty(); }, 5));
    CHECK(gaps <= tail.status.back()["frames_skipped"].get<int>());
    int prev_age = last_before["age"];
    int with_walker = 0;
    for (const auto& f : after.tracks) {
        if (const json* t = track_of(f, id)) {
            CHECK(t->at("age").get<int>() > prev_age);
            prev_age = t->at("age");
            ++with_walker;
        }
    }
    CHECK(with_walker + 2 >= static_cast<int>(after.tracks.size()));
    // The new frame period: the same walk now reports half the speed (the last frames, well
    // after the reload took effect).
    REQUIRE(track_of(after.tracks.back(), id) != nullptr);
    const double speed_after = mean_speed(after.tracks, 8);
    INFO("mean speed before " << speed_before << ", after " << speed_after);
    REQUIRE(speed_before > 0.3);  // the walker really walks, so halving is measurable
    CHECK(speed_after > 0.3 * speed_before);
    CHECK(speed_after < 0.7 * speed_before);
    // The new output settings: STATUS every 0.2 s; the file sink got the client's own lines.
    const size_t n = after.status.size();
    CHECK(seconds_between(after.status[n - 2], after.status[n - 1]) < 0.45);
    const auto in_file = tracks_lines_of(sink);
    REQUIRE(in_file.size() >= 5);
    const auto at = std::find(after.tracks_text.begin(), after.tracks_text.end(), in_file.front());
    REQUIRE(at != after.tracks_text.end());
    for (size_t k = 0; k < in_file.size() && at + k < after.tracks_text.end(); ++k)
        CHECK(in_file[k] == *(at + k));

    // A bad file: logged with its position, the running settings stay, the client stays.
    write_file(cfg, "output:\n  tcp:\n    max_clinets: 3\n");
    d.signal(SIGHUP);
    Stream later;
    REQUIRE(read_until(
        client, later, [](const Stream& s) { return s.status.size() >= 4; }, 10));
    CHECK(d.log().find("reload failed, keeping the running settings: " + cfg +
                       ":3:5: output.tcp.max_clinets: unknown key") != std::string::npos);
    const size_t m = later.status.size();
    CHECK(seconds_between(later.status[m - 2], later.status[m - 1]) < 0.45);  // still 0.2 s
    CHECK(track_of(later.tracks.back(), id) != nullptr);
    CHECK(tracks_lines_of(sink).size() > in_file.size());  // the sink still writes

    d.signal(SIGTERM);
    CHECK(d.wait(5) == 0);
}
