// The TRACKS/VERSION/STATUS/ERROR lines: key order, exact 64-bit times, rounding, valid JSON.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "persontrack/output/track_json.h"

using namespace persontrack;

namespace {
perception::FrameResult one_track_frame() {
    perception::FrameResult r;
    r.frame_id = 638;
    r.sensor_time_ns = 18446744073709551557ull;  // largest 64-bit prime: a double would mangle it
    perception::TrackOutput t;
    t.id = 7;
    t.state = perception::TrackState::Confirmed;
    t.x = 1.23456f;
    t.y = -2.0004f;
    t.z = 0.9f;
    t.vx = 0.1f;
    t.width = 0.5f;
    t.length = 0.4f;
    t.height = 1.75f;
    t.points = 412;
    t.age = 31;
    r.tracks.push_back(t);
    return r;
}
}  // namespace

TEST_CASE("iso_time prints UTC with milliseconds, truncating the rest") {
    // 2026-12-12T08:36:17 UTC is 1797064577 s; the extra 123456789 ns must print as .123.
    CHECK(output::iso_time(1797064577123456789ull) == "2026-12-12T08:36:17.123Z");
    CHECK(output::iso_time(0) == "1970-01-01T00:00:00.000Z");
}

TEST_CASE("tracks_line starts with class, keeps ns exact as a string and rounds metres") {
    const std::string line =
        output::tracks_line(one_track_frame(), 1797064577123456789ull, 3.14159);
    // Proves `class` is the first key (clients dispatch on it) and there is no newline.
    REQUIRE(line.rfind("{\"class\":\"TRACKS\",", 0) == 0);
    CHECK(line.find('\n') == std::string::npos);
    const auto j = nlohmann::json::parse(line);
    CHECK(j["frame_id"] == 638);
    CHECK(j["sensor_time_ns"] == "18446744073709551557");
    CHECK(j["time"] == "2026-12-12T08:36:17.123Z");
    CHECK(j["latency_ms"].get<double>() == Approx(3.14).margin(1e-9));
    REQUIRE(j["tracks"].size() == 1);
    const auto& t = j["tracks"][0];
    CHECK(t["id"] == 7);
    CHECK(t["state"] == "confirmed");
    CHECK(t["x"].get<double>() == 1.235);  // 3 decimals: the shortest text of the rounded value
    CHECK(t["y"].get<double>() == -2.0);
    CHECK(t["height"].get<double>() == 1.75);
    CHECK(t["points"] == 412);
    CHECK(t["age"] == 31);
    CHECK(t["missed"] == 0);
    CHECK(line.find("1.235,") != std::string::npos);  // no 1.2350000000000001 noise
    CHECK(j.find("tentative") == j.end());            // only written when requested
}

TEST_CASE("tracks_line is written for an empty frame (the heartbeat)") {
    perception::FrameResult r;
    r.frame_id = 1;
    const auto j = nlohmann::json::parse(output::tracks_line(r, 0, 0.0));
    CHECK(j["class"] == "TRACKS");
    CHECK(j["tracks"].is_array());
    CHECK(j["tracks"].empty());
    CHECK(j["sensor_time_ns"] == "0");
}

TEST_CASE("non-finite values never produce invalid JSON") {
    auto r = one_track_frame();
    r.tracks[0].vx = std::nanf("");
    r.tracks[0].vy = INFINITY;
    const std::string line = output::tracks_line(r, 0, NAN);
    const auto j = nlohmann::json::parse(line);  // throws if NaN leaked as text
    CHECK(j["tracks"][0]["vx"].get<double>() == 0.0);
    CHECK(j["tracks"][0]["vy"].get<double>() == 0.0);
}

TEST_CASE("tentative tracks appear in their own array when the pipeline reports them") {
    auto r = one_track_frame();
    perception::TrackOutput t;
    t.id = 9;
    t.state = perception::TrackState::Tentative;
    r.tentative.push_back(t);
    const auto j = nlohmann::json::parse(output::tracks_line(r, 0, 1.0));
    REQUIRE(j["tentative"].size() == 1);
    CHECK(j["tentative"][0]["state"] == "tentative");
    CHECK(j["tracks"].size() == 1);
}

TEST_CASE("VERSION, STATUS and ERROR lines carry class first and their fields") {
    output::VersionInfo v{"0.1.0", "OS-1-32-G", "1024x10", "default"};
    const std::string vl = output::version_line(v);
    REQUIRE(vl.rfind("{\"class\":\"VERSION\",", 0) == 0);
    const auto vj = nlohmann::json::parse(vl);
    CHECK(vj["release"] == "0.1.0");
    CHECK(vj["proto_major"] == output::kProtoMajor);
    CHECK(vj["proto_minor"] == output::kProtoMinor);

    output::StatusCounters s;
    s.packets = 6400;
    s.frames_skipped = 2;
    s.clients = 3;
    const std::string sl = output::status_line(s);
    REQUIRE(sl.rfind("{\"class\":\"STATUS\",", 0) == 0);
    const auto sj = nlohmann::json::parse(sl);
    CHECK(sj["packets"] == 6400);
    CHECK(sj["frames_skipped"] == 2);
    CHECK(sj["clients"] == 3);

    const std::string el = output::error_line("metadata \"x\" mismatch", 0);
    REQUIRE(el.rfind("{\"class\":\"ERROR\",", 0) == 0);
    CHECK(nlohmann::json::parse(el)["message"] == "metadata \"x\" mismatch");
}
