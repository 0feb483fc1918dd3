// The fusion at scale (docs/fusion.md): N simulated sensors' TRACKS streams published at 10 Hz
// through one local mosquitto, `persontrack fuse` subscribed to them. Streams: the four
// sensors of tools/scenarios-multi/corridor-four.yaml replayed by the pipeline, copied into
// N/4 corridors 60 m apart (one per wing), each sensor with its own serial and site pose.
// Reports per N: fused cycles per second, fusion latency (last input line -> fused line, from
// the fused lines' latency_ms) median / p90 / max, the fusion's and the broker's CPU, bytes per
// second per sensor on the broker. N = 4 first: the baseline of the same run.
//
//   build/bench_fusion [SECONDS [N...]]     # default 20 s, N = 4 16
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "../support/mqtt_broker.h"
#include "persontrack/output/mqtt_sink.h"
#include "persontrack/zones/site.h"

namespace fs = std::filesystem;
using nlohmann::json;
namespace {

const std::string kBin = std::string(PT_SOURCE_DIR) + "/build/persontrack";

struct Recorded {
    std::string sn;
    persontrack::zones::SitePose pose;
    std::vector<json> frames;  // TRACKS lines, sensor frame
};

persontrack::zones::SitePose pose_of(const fs::path& site_yaml) {
    std::ifstream in(site_yaml);
    persontrack::zones::SitePose p;
    for (std::string l; std::getline(in, l);) {
        double v = 0;
        if (std::sscanf(l.c_str(), "  x: %lf", &v) == 1) p.x = v;
        if (std::sscanf(l.c_str(), "  y: %lf", &v) == 1) p.y = v;
        if (std::sscanf(l.c_str(), "  z: %lf", &v) == 1) p.z = v;
        if (std::sscanf(l.c_str(), "  yaw_deg: %lf", &v) == 1) p.yaw_deg = v;
    }
    return p;
}

std::vector<Recorded> record(const fs::path& dir, int frames) {
    const std::string yaml =
        std::string(PT_SOURCE_DIR) + "/tools/scenarios-multi/corridor-four.yaml";
    if (pt_test::run_child({kBin, "sim", yaml, "--out", (dir / "c.pcap").string(), "--frames",
                            std::to_string(frames), "-q"},
                           (dir / "sim.log").string(), 1200) != 0)
        throw std::runtime_error("sim failed");
    std::vector<Recorded> out;
    for (const char* sn : {"992101000401", "992101000402", "992101000403", "992101000404"}) {
        const fs::path tracks = dir / ("c." + std::string(sn) + ".tracks.jsonl");
        if (pt_test::run_child({kBin, "replay", (dir / ("c." + std::string(sn) + ".pcap")).string(),
                                "--zero-latency", "-q", "--out", tracks.string()},
                               (dir / "replay.log").string(), 1200) != 0)
            throw std::runtime_error("replay failed");
        Recorded r{sn, pose_of(dir / ("c." + std::string(sn) + ".site.yaml")), {}};
        std::ifstream in(tracks);
        for (std::string l; std::getline(in, l);) r.frames.push_back(json::parse(l));
        out.push_back(std::move(r));
    }
    return out;
}

// Sensor i: corridor i/4's copy of recorded sensor i%4, tracks put in the site frame as a daemon
// with site.* set publishes them.
std::vector<std::string> stream_of(const Recorded& r, int wing, std::string& version) {
    persontrack::zones::SitePose p = r.pose;
    p.x += 60.0 * wing;
    version = json({{"class", "VERSION"},
                    {"release", "bench"},
                    {"sensor_sn", r.sn + "-" + std::to_string(wing)},
                    {"frame", "site"},
                    {"site",
                     {{"x", p.x},
                      {"y", p.y},
                      {"z", p.z},
                      {"yaw_deg", p.yaw_deg},
                      {"pitch_deg", 0},
                      {"roll_deg", 0}}}})
                  .dump();
    std::vector<std::string> lines;
    for (json f : r.frames) {
        for (auto& t : f["tracks"]) {
            const auto s = persontrack::zones::to_site(p, {t["x"], t["y"], t["z"]});
            const auto v = persontrack::zones::rotate_to_site(p, {t["vx"], t["vy"], 0});
            t["x"] = s.x, t["y"] = s.y, t["z"] = s.z, t["vx"] = v.x, t["vy"] = v.y;
        }
        lines.push_back(f.dump());
    }
    return lines;
}

double cpu_s(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t close = s.rfind(')');
    if (close == std::string::npos) return 0;
    std::istringstream rest(s.substr(close + 2));
    std::string f;
    double ut = 0, st = 0;
    for (int i = 3; i <= 15 && rest >> f; ++i) {
        if (i == 14) ut = std::stod(f);
        if (i == 15) st = std::stod(f);
    }
    return (ut + st) / double(sysconf(_SC_CLK_TCK));
}

double pct(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

void run(const std::vector<Recorded>& rec, int n, double seconds, const fs::path& dir,
         pt_test::Broker& broker, pid_t broker_pid) {
    pt_test::Subscriber sub(broker.port(), "bench/#");
    sub.wait_subscribed(5);
    const fs::path out = dir / ("fused-" + std::to_string(n) + ".jsonl");
    pt_test::Child fuse({kBin, "fuse", "--mqtt", broker.url(), "--sensors", "bench/+", "--publish",
                         "benchsite", "--out", out.string()},
                        (dir / "fuse.log").string());
    std::vector<std::unique_ptr<persontrack::output::MqttSink>> sinks;
    std::vector<std::vector<std::string>> streams;
    for (int i = 0; i < n; ++i) {
        std::string version;
        streams.push_back(stream_of(rec[size_t(i % 4)], i / 4, version));
        persontrack::output::MqttSinkOptions o;
        o.broker.host = "127.0.0.1";  // loopback only; an empty host never connects
        o.broker.port = broker.port();
        o.client_id = "bench-sensor-" + std::to_string(i);
        o.topic_prefix = "bench/s" + std::to_string(i);
        sinks.push_back(std::make_unique<persontrack::output::MqttSink>(o));
        sinks.back()->publish_line(version);
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const double fuse_cpu0 = cpu_s(fuse.pid()), broker_cpu0 = cpu_s(broker_pid);
    const size_t frames = std::min(streams[0].size(), size_t(seconds * 10));
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t k = 0; k < frames; ++k) {
        std::this_thread::sleep_until(t0 + std::chrono::milliseconds(100 * k));
        for (int i = 0; i < n; ++i) sinks[size_t(i)]->publish_line(streams[size_t(i)][k]);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const double fuse_cpu = cpu_s(fuse.pid()) - fuse_cpu0,
                 broker_cpu = cpu_s(broker_pid) - broker_cpu0;
    fuse.signal(SIGTERM);
    fuse.wait(5);
    size_t in_bytes = 0;
    for (const auto& r : sub.got())
        if (r.topic.size() > 7 && r.topic.compare(r.topic.size() - 7, 7, "/tracks") == 0)
            in_bytes += r.payload.size();
    std::vector<double> lat;
    size_t cycles = 0, tracks = 0;
    std::ifstream in(out);
    for (std::string l; std::getline(in, l);) {
        if (l.rfind("{\"class\":\"TRACKS\"", 0) != 0) continue;
        const json j = json::parse(l);
        ++cycles;
        tracks += j["tracks"].size();
        lat.push_back(j["latency_ms"].get<double>());
    }
    std::printf("| %d | %.1f | %.2f | %.2f | %.2f | %.2f | %.1f %% | %.1f %% | %.0f | %.1f |\n", n,
                double(cycles) / wall, pct(lat, 0.5), pct(lat, 0.9), pct(lat, 1.0),
                double(tracks) / std::max<size_t>(cycles, 1), 100 * fuse_cpu / wall,
                100 * broker_cpu / wall, double(in_bytes) / wall / n, double(frames) / wall);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    if (pt_test::mosquitto_bin().empty()) {
        std::fprintf(stderr, "bench_fusion: needs Debian's mosquitto\n");
        return 0;
    }
    const double seconds = argc > 1 ? std::stod(argv[1]) : 20;
    std::vector<int> ns;
    for (int i = 2; i < argc; ++i) ns.push_back(std::stoi(argv[i]));
    if (ns.empty()) ns = {4, 16};
    const fs::path dir =
        fs::temp_directory_path() / ("persontrack-bench-fusion-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const auto rec = record(dir, int(seconds * 10) + 20);
    pt_test::Broker broker(dir);
    if (!broker.start()) return 1;
    std::printf(
        "| sensors | fused cycles/s | latency median ms | p90 ms | max ms | fused tracks/cycle | "
        "fusion CPU | broker CPU | bytes/s per sensor in | publish ticks/s |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n");
    for (int n : ns) run(rec, n, seconds, dir, broker, broker.pid());
    return 0;
}
