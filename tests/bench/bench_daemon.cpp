// The whole daemon path at the sensor's real rate: a simulated capture's packets sent over
// loopback UDP with their capture pacing into an in-process Daemon (same threads as
// persontrackd), its TRACKS lines read over TCP. Per frame: last packet of the frame sent ->
// its TRACKS line received (median, p99, max); CPU of each daemon thread over the run; the
// daemon's resident memory; drops.
//
//   build/bench_daemon                 # 32 and 128 beams at 1024x20 and 2048x10, 10 s each
//   PT_BENCH_SECONDS=30 build/bench_daemon --benchmark_filter=1024x20
//
// The benchmark's "Time" column is the median latency; the counters carry the rest.
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <dirent.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "persontrack/daemon/config.h"
#include "persontrack/daemon/daemon.h"
#include "persontrack/ouster/packet_format.h"
#include "persontrack/sim/sensor_model.h"
#include "persontrack/sim/simulator.h"

using namespace persontrack;
using Steady = std::chrono::steady_clock;

namespace {

struct Packet {
    io::UdpDatagram d;
    bool lidar = false;
    int frame_id = -1;  // lidar packets only
    bool last_of_frame = false;
};

struct Capture {
    std::string meta_path;
    std::vector<Packet> packets;
    int frames = 0;
    double period_s = 0.1;
};

// Seconds of capture to send (PT_BENCH_SECONDS, default 10): 200 frames at 20 Hz.
double seconds_wanted() {
    const char* e = std::getenv("PT_BENCH_SECONDS");
    return e && std::atof(e) > 0 ? std::atof(e) : 10.0;
}

// The scenario, its sensor replaced by a built-in model ("" keeps the scenario's own).
sim::Scenario load_with_sensor(const std::string& scenario, const std::string& model) {
    const std::string path = std::string(PT_SOURCE_DIR) + "/tools/scenarios/" + scenario + ".yaml";
    if (model.empty()) return sim::load_scenario(path);
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key = "\nsensor:\n";
    const auto at = text.find(key);
    if (at != std::string::npos)
        text.insert(at + key.size(), "  metadata: builtin:" + model + "\n");
    return sim::parse_scenario(text, path, std::string(PT_SOURCE_DIR) + "/tools/scenarios");
}

// Simulates the scenario's first frames into memory (packets with capture times) + metadata file.
Capture simulate(const std::string& scenario, const std::string& model, double seconds) {
    sim::Simulator s(load_with_sensor(scenario, model), 1);
    Capture c;
    const auto dir = std::filesystem::temp_directory_path() /
                     ("persontrack-bench-daemon-" + std::to_string(::getpid()));
    const std::string name = scenario + (model.empty() ? "" : "-" + model);
    std::filesystem::create_directories(dir);
    c.meta_path = (dir / (name + ".json")).string();
    std::ofstream(c.meta_path) << sim::metadata_json(s.info());
    c.period_s = s.frame_period_s();
    const auto& pf = s.format();
    sim::SimFrame f;
    c.frames = std::min(int(seconds / c.period_s + 0.5), s.frame_count());
    for (int i = 0; i < c.frames; ++i) {
        s.frame(i, f);
        for (auto& d : s.datagrams(f)) {
            Packet p;
            p.lidar = d.payload.size() == pf.lidar_packet_size;
            if (p.lidar)
                p.frame_id =
                    pf.profile == ouster::LidarProfile::Legacy
                        ? ouster::col_frame_id(pf, ouster::nth_col(pf, 0, d.payload.data()))
                        : ouster::read_packet_header(pf, d.payload.data()).frame_id;
            p.d = std::move(d);
            c.packets.push_back(std::move(p));
        }
    }
    int last = -1;  // the last lidar packet of each frame id completes its scan
    for (size_t i = 0; i < c.packets.size(); ++i) {
        if (!c.packets[i].lidar) continue;
        if (last >= 0 && c.packets[size_t(last)].frame_id != c.packets[i].frame_id)
            c.packets[size_t(last)].last_of_frame = true;
        last = int(i);
    }
    if (last >= 0) c.packets[size_t(last)].last_of_frame = true;
    return c;
}

// CPU time (ns) of each named thread of this process: schedstat when the kernel has it, else
// utime+stime from stat in clock ticks.
std::map<std::string, double> thread_cpu_ns() {
    std::map<std::string, double> out;
    DIR* dir = ::opendir("/proc/self/task");
    if (!dir) return out;
    const double tick_ns = 1e9 / double(::sysconf(_SC_CLK_TCK));
    while (dirent* e = ::readdir(dir)) {
        if (e->d_name[0] == '.') continue;
        const std::string base = std::string("/proc/self/task/") + e->d_name;
        std::string name;
        std::getline(std::ifstream(base + "/comm"), name);
        double ns = -1;
        std::ifstream sched(base + "/schedstat");
        if (!(sched >> ns)) {
            std::string stat;
            std::getline(std::ifstream(base + "/stat"), stat);
            std::istringstream fields(stat.substr(stat.rfind(')') + 2));
            std::string f;
            double utime = 0, stime = 0;
            for (int k = 3; k <= 15 && fields >> f; ++k) {
                if (k == 14) utime = std::stod(f);
                if (k == 15) stime = std::stod(f);
            }
            ns = (utime + stime) * tick_ns;
        }
        out[name] += ns;
    }
    ::closedir(dir);
    return out;
}

// Resident set (VmRSS) or its peak (VmHWM) of this process in MiB, from /proc/self/status.
double rss_mib(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::string key = std::string(field) + ":";
    while (std::getline(in, line))
        if (line.compare(0, key.size(), key) == 0)
            return std::atof(line.c_str() + key.size()) / 1024;
    return -1;
}

// CPU (ns) of all the daemon's threads (named pt-*) together.
double daemon_cpu_ns(const std::map<std::string, double>& cpu) {
    double sum = 0;
    for (const auto& [name, ns] : cpu)
        if (name.compare(0, 3, "pt-") == 0) sum += ns;
    return sum;
}

// A blocking TCP line reader on its own thread, stamping each TRACKS line's arrival.
class TracksReader {
public:
    explicit TracksReader(uint16_t port) {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(port);
        ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
        ok_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
        timeval tv{0, 200000};
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        thread_ = std::thread([this] { run(); });
    }
    ~TracksReader() {
        stop();
        ::close(fd_);
    }
    bool ok() const { return ok_; }
    // frame_id -> arrival; daemon latency_ms of each line. Call after stop().
    std::map<int, Steady::time_point> arrivals;
    std::vector<double> daemon_latency_ms;
    std::atomic<int> lines{0};
    void stop() {
        stop_ = true;
        if (thread_.joinable()) thread_.join();
    }

private:
    void run() {
        std::string buf;
        char tmp[65536];
        while (!stop_) {
            const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
            if (n == 0) break;
            if (n < 0) continue;  // timeout: look at stop_
            const auto now = Steady::now();
            buf.append(tmp, size_t(n));
            size_t nl;
            while ((nl = buf.find('\n')) != std::string::npos) {
                take(buf.substr(0, nl), now);
                buf.erase(0, nl + 1);
            }
        }
    }
    // Cheap field scan rather than a JSON parse: the reader shares the cores with the daemon.
    void take(const std::string& line, Steady::time_point now) {
        static const std::string prefix = "{\"class\":\"TRACKS\"";
        if (line.compare(0, prefix.size(), prefix) != 0) return;
        const auto f = line.find("\"frame_id\":");
        const auto l = line.find("\"latency_ms\":");
        if (f == std::string::npos) return;
        arrivals.emplace(std::atoi(line.c_str() + f + 11), now);
        if (l != std::string::npos) daemon_latency_ms.push_back(std::atof(line.c_str() + l + 13));
        ++lines;
    }

    int fd_ = -1;
    bool ok_ = false;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

// scenario: a file of tools/scenarios; model: a built-in sensor replacing its own ("" keeps it).
void BM_DaemonPath(benchmark::State& state, const char* scenario, const char* model) {
    spdlog::set_level(spdlog::level::warn);
    const Capture cap = simulate(scenario, model, seconds_wanted());
    for (auto _ : state) {
        // The capture is held in memory by the bench: the daemon's own memory is the growth.
        const double rss_before = rss_mib("VmRSS");
        daemon::DaemonConfig config = daemon::load_config("", {{"sensor.metadata", cap.meta_path},
                                                               {"sensor.bind", "127.0.0.1"},
                                                               {"sensor.lidar_port", "0"},
                                                               {"sensor.imu_port", "0"},
                                                               {"output.tcp.listen", "127.0.0.1:0"},
                                                               {"log.level", "warn"}});
        daemon::DaemonOptions options;
        options.handle_signals = false;
        daemon::Daemon d(config, options);
        d.start();
        // The threads name themselves as they start; wait for all three before the first sample.
        for (int i = 0; i < 200 && thread_cpu_ns().size() < 4; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        TracksReader reader(d.tcp_port());
        if (!reader.ok()) {
            state.SkipWithError("cannot connect to the daemon's TCP port");
            return;
        }
        const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
        const int sndbuf = 4 << 20;
        ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
        sockaddr_in lidar{}, imu{};
        lidar.sin_family = imu.sin_family = AF_INET;
        ::inet_pton(AF_INET, "127.0.0.1", &lidar.sin_addr);
        imu.sin_addr = lidar.sin_addr;
        lidar.sin_port = htons(d.lidar_port());
        imu.sin_port = htons(d.imu_port());

        // Send at the capture's own pacing, stamping the last packet of every frame.
        std::map<int, Steady::time_point> sent;
        const auto cpu0 = thread_cpu_ns();
        const auto t0 = Steady::now();
        const uint64_t first = cap.packets.front().d.timestamp_ns;
        uint64_t send_errors = 0;
        for (const Packet& p : cap.packets) {
            std::this_thread::sleep_until(
                t0 + std::chrono::nanoseconds(int64_t(p.d.timestamp_ns) - int64_t(first)));
            const sockaddr_in& to = p.lidar ? lidar : imu;
            if (::sendto(fd, p.d.payload.data(), p.d.payload.size(), 0,
                         reinterpret_cast<const sockaddr*>(&to), sizeof to) < 0)
                ++send_errors;
            if (p.last_of_frame) sent[p.frame_id] = Steady::now();
        }
        ::close(fd);
        // The last frame's line, or give up a second after it should have come.
        const auto give_up = Steady::now() + std::chrono::seconds(2);
        while (reader.lines < int(sent.size()) && Steady::now() < give_up)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        const double wall_ns = std::chrono::duration<double, std::nano>(Steady::now() - t0).count();
        const auto cpu1 = thread_cpu_ns();
        const auto snap = d.snapshot();
        const double rss_after = rss_mib("VmRSS");
        reader.stop();

        std::vector<double> lat_ms;
        for (const auto& [fid, at] : reader.arrivals) {
            const auto s = sent.find(fid);
            if (s != sent.end())
                lat_ms.push_back(std::chrono::duration<double, std::milli>(at - s->second).count());
        }
        auto cpu_pct = [&](const std::string& name) {
            const auto a = cpu0.find(name), b = cpu1.find(name);
            return a == cpu0.end() || b == cpu1.end() ? -1.0
                                                      : 100.0 * (b->second - a->second) / wall_ns;
        };
        const double median = percentile(lat_ms, 0.5);
        state.SetIterationTime(median / 1000.0);
        state.counters["frames"] = double(sent.size());
        if (sent.size() > 1)  // achieved send rate: the sender kept the sensor's pace
            state.counters["rate_hz"] =
                double(sent.size() - 1) /
                std::chrono::duration<double>(sent.rbegin()->second - sent.begin()->second).count();
        state.counters["lines"] = double(lat_ms.size());
        state.counters["missing_lines"] = double(sent.size() - lat_ms.size());
        state.counters["p50_ms"] = median;
        state.counters["p99_ms"] = percentile(lat_ms, 0.99);
        state.counters["max_ms"] = percentile(lat_ms, 1.0);
        state.counters["daemon_p50_ms"] = percentile(reader.daemon_latency_ms, 0.5);
        state.counters["cpu_input_pct"] = cpu_pct("pt-input");
        state.counters["cpu_worker_pct"] = cpu_pct("pt-worker");
        state.counters["cpu_output_pct"] = cpu_pct("pt-output");
        const double cpu_all = 100.0 * (daemon_cpu_ns(cpu1) - daemon_cpu_ns(cpu0)) / wall_ns;
        state.counters["cpu_daemon_pct"] = cpu_all;
        state.counters["rss_daemon_mib"] = rss_after - rss_before;
        state.counters["rss_process_mib"] = rss_after;
        state.counters["packets"] = double(snap.lidar_packets);
        state.counters["packets_lost"] = double(snap.lost_packets);
        state.counters["packets_late"] = double(snap.late_packets);
        state.counters["scans_dropped"] = double(snap.scans_dropped);
        state.counters["scans_incomplete"] = double(snap.scans_incomplete);
        state.counters["send_errors"] = double(send_errors);
        std::fprintf(stderr,
                     "%s: %zu frames at %.0f Hz, %zu lines: latency (last packet sent -> TRACKS "
                     "line received) median %.2f ms, p99 %.2f ms, max %.1f ms; CPU of one core: "
                     "input %.1f %%, worker %.1f %%, output %.1f %%, all pt-* threads %.1f %%; "
                     "RSS daemon %.1f MiB (process %.1f MiB); %llu packets, %llu lost, "
                     "%llu late, %llu scans dropped, %llu incomplete\n",
                     scenario, sent.size(), 1.0 / cap.period_s, lat_ms.size(), median,
                     percentile(lat_ms, 0.99), percentile(lat_ms, 1.0), cpu_pct("pt-input"),
                     cpu_pct("pt-worker"), cpu_pct("pt-output"), cpu_all, rss_after - rss_before,
                     rss_after, (unsigned long long)snap.lidar_packets,
                     (unsigned long long)snap.lost_packets, (unsigned long long)snap.late_packets,
                     (unsigned long long)snap.scans_dropped,
                     (unsigned long long)snap.scans_incomplete);
    }
    std::filesystem::remove(cap.meta_path);
}

BENCHMARK_CAPTURE(BM_DaemonPath, 1024x20, "baseline-1024x20", "")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DaemonPath, 2048x10, "baseline-2048x10", "")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
// 128 beams (the OS-0-128's metadata) at its two densest modes: 4x the pixels of the above.
BENCHMARK_CAPTURE(BM_DaemonPath, 128x1024x20, "baseline-1024x20", "OS-0-128")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DaemonPath, 128x2048x10, "baseline-2048x10", "OS-0-128")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
