// The whole chain on loopback: a simulated two-sensor site (tests/scenarios-multi/
// fuse-handover.yaml), one real persontrackd per sensor replaying its capture at real rate and
// publishing its site-frame tracks to a real mosquitto, and `persontrack fuse` subscribed to
// them, publishing the fused stream back to the broker. Also the same fusion over TCP.
#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "daemon/loopback_daemon.h"
#include "support/mqtt_broker.h"
#include "support/paths.h"

using nlohmann::json;
using pt_test::Broker;
using pt_test::Subscriber;
using pt_test::wait_until;
namespace fs = std::filesystem;

namespace {

struct SiteSensor {
    std::string sn;
    double x, y, yaw;
};
const SiteSensor kA{"992101000601", 0.6, 3.0, 0}, kB{"992101000602", 15.4, 3.0, 180};

// The scene simulated once per test run: a capture + metadata per sensor and the site truth.
const fs::path& site_capture() {
    static const fs::path dir = [] {
        const fs::path d = pt_test::scratch_dir("fuse-site");
        const int rc = pt_test::run_child(
            {pt_test::persontrack_bin(), "sim",
             (pt_test::source_dir() / "tests" / "scenarios-multi" / "fuse-handover.yaml").string(),
             "--out", (d / "h.pcap").string(), "--truth", (d / "h.truth.jsonl").string(), "-q"},
            (d / "sim.log").string(), 600);
        REQUIRE(rc == 0);
        return d;
    }();
    return dir;
}

std::vector<std::string> daemon_args(const SiteSensor& s, const std::vector<std::string>& extra) {
    const fs::path& d = site_capture();
    std::vector<std::string> a = {"--replay", (d / ("h." + s.sn + ".pcap")).string(),
                                  "--rate",   "1",
                                  "--set",    "site.x=" + std::to_string(s.x),
                                  "--set",    "site.y=" + std::to_string(s.y),
                                  "--set",    "site.z=1.3",
                                  "--set",    "site.yaw_deg=" + std::to_string(s.yaw)};
    a.insert(a.end(), extra.begin(), extra.end());
    return pt_test::loopback_daemon_args((d / ("h." + s.sn + ".json")).string(), a);
}

// What the fused stream said: every confirmed track's id, place and sources by cycle.
struct Seen {
    int64_t id;
    double x, y;
    std::vector<std::string> sources;
};
std::vector<std::vector<Seen>> fused_tracks(const std::vector<std::string>& lines) {
    std::vector<std::vector<Seen>> out;
    for (const auto& l : lines) {
        const json j = json::parse(l);
        if (j["class"] != "TRACKS") continue;
        REQUIRE(j["frame"] == "site");
        std::vector<Seen> cycle;
        for (const auto& t : j["tracks"])
            if (t["state"] == "confirmed")
                cycle.push_back({t["id"].get<int64_t>(), t["x"].get<double>(), t["y"].get<double>(),
                                 t["sources"].get<std::vector<std::string>>()});
        out.push_back(cycle);
    }
    return out;
}

// Person 1 walks along y = 2 from x 2.5 to 13.5; person 2 paces at y = 4.3 in the overlap.
void check_one_track_per_person(const std::vector<std::vector<Seen>>& cycles) {
    std::map<int64_t, int> cycles_of;  // fused id -> cycles confirmed
    std::set<int64_t> walker_start, walker_end;
    std::set<std::vector<std::string>> walker_sources;
    for (const auto& c : cycles)
        for (const auto& t : c) {
            ++cycles_of[t.id];
            if (std::abs(t.y - 2.0) > 0.6) continue;
            if (t.x < 5) walker_start.insert(t.id);
            if (t.x > 12) walker_end.insert(t.id);
            walker_sources.insert(t.sources);
        }
    int lasting = 0;
    for (const auto& [id, n] : cycles_of) lasting += n >= 10 ? 1 : 0;
    INFO("fused ids confirmed for 10+ cycles: " << lasting);
    CHECK(lasting == 2);  // two people, two fused tracks: no duplicate, no new id at a handover
    REQUIRE(walker_start.size() == 1);
    CHECK(walker_end == walker_start);  // the walker's global id survived the handover
    CHECK(walker_sources.count({kA.sn}) == 1);
    CHECK(walker_sources.count({kA.sn, kB.sn}) == 1);  // seen by both in the overlap
    CHECK(walker_sources.count({kB.sn}) == 1);
}

std::vector<std::string> payloads(Subscriber& sub, const std::string& topic) {
    std::vector<std::string> out;
    for (const auto& r : sub.on(topic)) out.push_back(r.payload);
    return out;
}

bool walker_handed_over(const std::vector<std::string>& lines) {
    for (const auto& c : fused_tracks(lines))
        for (const auto& t : c)
            if (t.x > 12 && std::abs(t.y - 2.0) < 0.6 &&
                t.sources == std::vector<std::string>{kB.sn})
                return true;
    return false;
}

}  // namespace

TEST_CASE(
    "fuse over MQTT: two daemons, one broker, one fused track per person, a killed sensor "
    "reported",
    "[fusion][mqtt]") {
    // Proves on real processes: the fusion subscribes to the daemons' topics, publishes TRACKS
    // with "frame":"site"; each person is one fused track; the walker keeps one global id
    // from A's view through the overlap into B's; after SIGKILL of daemon A its will makes the
    // fused STATUS name it in sensors_gone while the fused stream goes on with B's tracks.
    PT_REQUIRE_MOSQUITTO();
    const fs::path dir = pt_test::scratch_dir("fuse-mqtt");
    site_capture();
    Broker broker(dir);
    REQUIRE(broker.start());
    Subscriber sub(broker.port(), "pt/site/#");
    REQUIRE(sub.wait_subscribed(5));
    pt_test::Child fuse(
        {pt_test::persontrack_bin(), "fuse", "--mqtt", broker.url(), "--sensors", "pt/fuse/+",
         "--publish", "pt/site", "--out", (dir / "fused.jsonl").string()},
        (dir / "fuse.log").string());
    REQUIRE(fuse.started());
    auto mqtt_of = [&](const SiteSensor& s) {
        return std::vector<std::string>{"--set", "output.mqtt.url=" + broker.url(), "--set",
                                        "output.mqtt.topic_prefix=pt/fuse/" + s.sn};
    };
    pt_test::Child a(daemon_args(kA, mqtt_of(kA)), (dir / "a.log").string());
    pt_test::Child b(daemon_args(kB, mqtt_of(kB)), (dir / "b.log").string());
    REQUIRE(wait_until([&] { return walker_handed_over(payloads(sub, "pt/site/tracks")); }, 90));
    a.signal(SIGKILL);
    REQUIRE(a.wait(5) == 128 + SIGKILL);
    const size_t before = sub.on("pt/site/tracks").size();
    REQUIRE(wait_until(
        [&] {
            for (const auto& s : payloads(sub, "pt/site/status")) {
                const json j = json::parse(s);
                if (j.contains("sensors_gone") && j["sensors_gone"] == json::array({kA.sn}))
                    return true;
            }
            return false;
        },
        10));
    CHECK(wait_until([&] { return sub.on("pt/site/tracks").size() > before + 5; }, 10));
    CHECK(fuse.running());
    const auto lines = payloads(sub, "pt/site/tracks");
    check_one_track_per_person(fused_tracks(lines));
    CHECK(json::parse(sub.on("pt/site/version").front().payload)["frame"] == "site");
    fuse.signal(SIGTERM);
    CHECK(fuse.wait(5) == 0);
}

TEST_CASE("fuse over TCP: the daemons' TCP streams fused the same way", "[fusion][tcp]") {
    // Proves the TCP input: `--tcp HOST:PORT` per daemon, VERSION read from each stream for
    // the pose and frame; the walker is one global id through the handover and every person
    // one fused track, in the file the fusion writes.
    const fs::path dir = pt_test::scratch_dir("fuse-tcp");
    site_capture();
    pt_test::Child a(daemon_args(kA, {}), (dir / "a.log").string());
    pt_test::Child b(daemon_args(kB, {}), (dir / "b.log").string());
    const char* port_re = R"(track stream on tcp \S+ \(port (\d+)\))";  // a replay binds no UDP
    const int pa = a.wait_log_int(port_re, 20), pb = b.wait_log_int(port_re, 20);
    REQUIRE(pa > 0);
    REQUIRE(pb > 0);
    const fs::path out = dir / "fused.jsonl";
    pt_test::Child fuse(
        {pt_test::persontrack_bin(), "fuse", "--tcp", "127.0.0.1:" + std::to_string(pa), "--tcp",
         "127.0.0.1:" + std::to_string(pb), "--out", out.string()},
        (dir / "fuse.log").string());
    auto lines = [&] {
        std::vector<std::string> v;
        std::ifstream in(out);
        for (std::string l; std::getline(in, l);)
            if (!l.empty() && l.back() == '}') v.push_back(l);
        return v;
    };
    REQUIRE(wait_until([&] { return walker_handed_over(lines()); }, 90));
    fuse.signal(SIGTERM);
    CHECK(fuse.wait(5) == 0);
    check_one_track_per_person(fused_tracks(lines()));
}
