// Issue 15's scale check as a test: 16 sensors' TRACKS streams published at 10 Hz through one
// real mosquitto, one `persontrack fuse` subscribed to them. The speed figures (latency, CPU,
// bytes per sensor) are measured by bench_fusion, not asserted here.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "persontrack/output/mqtt_sink.h"
#include "support/mqtt_broker.h"
#include "support/paths.h"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr int kSensors = 16, kPersons = 2, kTicks = 80;  // 8 s at 10 Hz

std::string serial(int i) { return "99210100070" + std::to_string(10 + i); }

// Sensor i watches its own 20 m bay of a long hall; its two persons walk along x at 1 m/s.
std::string version_line(int i) {
    return json({{"class", "VERSION"},
                 {"release", "test"},
                 {"sensor_sn", serial(i)},
                 {"frame", "site"},
                 {"site", {{"x", 20.0 * i}, {"y", 0.0}, {"z", 2.5}, {"yaw_deg", 0.0}}}})
        .dump();
}

std::string tracks_line(int i, int tick) {
    json tracks = json::array();
    for (int k = 0; k < kPersons; ++k)
        tracks.push_back({{"id", k + 1},
                          {"state", "confirmed"},
                          {"x", 20.0 * i + 2.0 + 0.1 * tick},
                          {"y", 1.5 + 3.0 * k},
                          {"z", -1.6},
                          {"vx", 1.0},
                          {"vy", 0.0},
                          {"width", 0.5},
                          {"length", 0.4},
                          {"height", 1.75},
                          {"points", 120},
                          {"age", tick + 1},
                          {"missed", 0}});
    return json({{"class", "TRACKS"},
                 {"frame_id", tick},
                 {"sensor_time_ns", std::to_string(100'000'000'000LL + 100'000'000LL * tick)},
                 {"frame", "site"},
                 {"tracks", tracks}})
        .dump();
}

int bay_of(double x) { return int(std::floor(x / 20.0)); }

}  // namespace

TEST_CASE("fuse keeps up with 16 sensors on one broker: every person one fused track, one id",
          "[fusion][mqtt][scale]") {
    // Proves the fusion scales to 16 sensors through one real broker without losing or merging
    // anything: it runs a cycle per tick (not one catch-up at the end), reads every line, never
    // calls a sensor gone, and each of the 32 persons is one fused track with one global id
    // whose sources are exactly the sensor of its bay.
    PT_REQUIRE_MOSQUITTO();
    const fs::path dir = pt_test::scratch_dir("fuse-scale");
    pt_test::Broker broker(dir);
    REQUIRE(broker.start());
    const fs::path out = dir / "fused.jsonl";
    pt_test::Child fuse(
        {pt_test::persontrack_bin(), "fuse", "--mqtt", broker.url(), "--sensors", "scale/+",
         "--publish", "scalesite", "--silence", "5", "--out", out.string()},
        (dir / "fuse.log").string());
    REQUIRE(fuse.started());
    std::vector<std::unique_ptr<persontrack::output::MqttSink>> sinks;
    for (int i = 0; i < kSensors; ++i) {
        persontrack::output::MqttSinkOptions o;
        o.broker.host = "127.0.0.1";
        o.broker.port = broker.port();
        o.client_id = "scale-sensor-" + std::to_string(i);
        o.topic_prefix = "scale/" + serial(i);
        sinks.push_back(std::make_unique<persontrack::output::MqttSink>(o));
        sinks.back()->publish_line(version_line(i));
    }
    REQUIRE(pt_test::wait_until(
        [&] {
            for (const auto& s : sinks)
                if (!s->counters().connected) return false;
            return true;
        },
        10));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // retained VERSIONs reach fuse
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kTicks; ++k) {
        std::this_thread::sleep_until(t0 + std::chrono::milliseconds(100 * k));
        for (int i = 0; i < kSensors; ++i) sinks[size_t(i)]->publish_line(tracks_line(i, k));
    }
    // The last tick's tracks are fused once the fused stream holds a person past x = 9.
    auto lines = [&] {
        std::vector<json> v;
        std::ifstream in(out);
        for (std::string l; std::getline(in, l);) v.push_back(json::parse(l));
        return v;
    };
    REQUIRE(pt_test::wait_until(
        [&] {
            for (const auto& j : lines())
                if (j["class"] == "TRACKS")
                    for (const auto& t : j["tracks"])
                        if (t["x"].get<double>() > 9.85 && t["x"].get<double>() < 20) return true;
            return false;
        },
        20));
    fuse.signal(SIGTERM);
    CHECK(fuse.wait(5) == 0);

    int cycles = 0;
    size_t max_confirmed = 0;
    std::map<int64_t, int> cycles_of;
    std::map<int64_t, std::set<std::string>> sources_of;
    std::map<int64_t, std::set<int>> bays_of;
    json last_status;
    for (const auto& j : lines()) {
        if (j["class"] == "STATUS") last_status = j;
        if (j["class"] != "TRACKS") continue;
        ++cycles;
        size_t confirmed = 0;
        for (const auto& t : j["tracks"]) {
            if (t["state"] != "confirmed") continue;
            ++confirmed;
            const int64_t id = t["id"].get<int64_t>();
            ++cycles_of[id];
            for (const auto& s : t["sources"]) sources_of[id].insert(s.get<std::string>());
            bays_of[id].insert(bay_of(t["x"].get<double>()));
        }
        max_confirmed = std::max(max_confirmed, confirmed);
    }
    INFO("fused cycles " << cycles << ", fused ids " << cycles_of.size());
    CHECK(cycles >= kTicks / 2);                             // a cycle per tick, not one at the end
    CHECK(max_confirmed == size_t(kSensors * kPersons));     // never a duplicate
    CHECK(cycles_of.size() == size_t(kSensors * kPersons));  // never a second id for a person
    for (const auto& [id, bays] : bays_of) {
        INFO("fused id " << id);
        REQUIRE(bays.size() == 1);
        CHECK(sources_of[id] == std::set<std::string>{serial(*bays.begin())});
        CHECK(cycles_of[id] >= cycles / 2);
    }
    REQUIRE(last_status.is_object());
    CHECK(last_status["bad_lines"] == 0);
    CHECK(last_status["sensors_gone"] == json::array());
    CHECK(last_status["sensors"].size() == size_t(kSensors));
}
