// Test helpers for the daemon-level reliability tests: simulated captures, persontrackd's
// command line, a random-datagram flood sender, the daemon's STATUS/TRACKS as read over TCP.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

namespace pt_rel {

// Sanitizer builds run the daemon several times slower: there the tests send at half the rate
// and accept scans the worker skipped (newest wins) as long as STATUS counts every one.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
constexpr double kSendRate = kSanitized ? 0.5 : 1.0;

struct SimCapture {
    std::string pcap, meta;
    int frames = 0;
};

// A simulated scenario from tools/scenarios at a given lidar mode, made once per test process.
inline const SimCapture& sim_capture(const std::string& scenario, const std::string& lidar_mode,
                                     int frames) {
    static std::map<std::string, SimCapture> made;
    const std::string key = scenario + "-" + lidar_mode + "-" + std::to_string(frames);
    auto it = made.find(key);
    if (it != made.end()) return it->second;
    const auto dir = pt_test::scratch_dir("rel-sim");
    SimCapture c{(dir / (key + ".pcap")).string(), (dir / (key + ".json")).string(), frames};
    auto spec = persontrack::sim::load_scenario(
        (pt_test::source_dir() / "tools" / "scenarios" / (scenario + ".yaml")).string());
    spec.sensor.lidar_mode = lidar_mode;
    persontrack::sim::Simulator sim(spec, 1);
    persontrack::sim::write_simulation(sim, c.pcap, "", c.meta, frames);
    return made.emplace(key, c).first->second;
}

// persontrackd on loopback with free ports; extra "--set" pairs or flags appended.
inline std::vector<std::string> daemon_args(const std::string& meta,
                                            const std::vector<std::string>& extra = {}) {
    std::vector<std::string> a = pt_test::loopback_daemon_args(
        meta, {"--set", "output.status_interval_s=0.25", "--set", "log.level=info"});
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

using pt_test::Ports;

inline Ports wait_ports(pt_test::Child& d) { return pt_test::wait_ports(d, 20); }

inline std::vector<std::string> child_env() { return pt_test::sanitizer_child_env(); }

// Open file descriptors of a process (a leak shows as a growing count).
inline int fd_count(pid_t pid) {
    std::error_code ec;
    int n = 0;
    for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
         !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
        ++n;
    return ec ? -1 : n;
}

// A plain TCP connection to 127.0.0.1:port (for peers that only write); -1 on failure.
inline int tcp_connect(uint16_t port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) return fd;
    if (fd >= 0) ::close(fd);
    return -1;
}

// Sends datagrams from src_ip (any port) to 127.0.0.1:port at rate_hz on its own thread;
// make(rng, buf) fills one datagram.
class UdpFlood {
public:
    using Make = std::function<void(std::mt19937&, std::vector<uint8_t>&)>;
    UdpFlood(const std::string& src_ip, int port, double rate_hz, Make make, uint32_t seed)
        : rng_(seed) {
        fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
        sockaddr_in src{};
        src.sin_family = AF_INET;
        ::inet_pton(AF_INET, src_ip.c_str(), &src.sin_addr);
        ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&src), sizeof src) == 0;
        dst_.sin_family = AF_INET;
        dst_.sin_port = htons(static_cast<uint16_t>(port));
        ::inet_pton(AF_INET, "127.0.0.1", &dst_.sin_addr);
        thread_ = std::thread([this, rate_hz, make] { run(rate_hz, make); });
    }
    ~UdpFlood() {
        stop();
        if (fd_ >= 0) ::close(fd_);
    }
    UdpFlood(const UdpFlood&) = delete;
    UdpFlood& operator=(const UdpFlood&) = delete;

    bool ok() const { return ok_; }
    void stop() {
        stop_ = true;
        if (thread_.joinable()) thread_.join();
    }
    uint64_t sent() const { return sent_; }

private:
    void run(double rate_hz, const Make& make) {
        std::vector<uint8_t> buf;
        const auto t0 = std::chrono::steady_clock::now();
        while (!stop_ && ok_) {
            const double el =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            // Catch up to the due count, so the average rate holds even if sleeps run long.
            while (sent_ < static_cast<uint64_t>(el * rate_hz) && !stop_) {
                make(rng_, buf);
                if (::sendto(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&dst_),
                             sizeof dst_) >= 0)
                    ++sent_;
                else
                    break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    }

    int fd_ = -1;
    bool ok_ = false;
    sockaddr_in dst_{};
    std::mt19937 rng_;
    std::atomic<bool> stop_{false};
    std::atomic<uint64_t> sent_{0};
    std::thread thread_;
};

// Random bytes of a random size in [lo, hi], never one of the sizes in avoid.
inline UdpFlood::Make random_datagrams(size_t lo, size_t hi, std::vector<size_t> avoid = {}) {
    return [lo, hi, avoid](std::mt19937& rng, std::vector<uint8_t>& buf) {
        std::uniform_int_distribution<size_t> size(lo, hi);
        size_t n;
        do n = size(rng);
        while (std::find(avoid.begin(), avoid.end(), n) != avoid.end());
        buf.resize(n);
        for (auto& b : buf) b = static_cast<uint8_t>(rng());
    };
}

// What a TCP client saw: TRACKS by frame id and the last STATUS.
struct Stream {
    std::map<int, nlohmann::json> tracks;
    nlohmann::json last_status;
    std::vector<nlohmann::json> errors;
    int tracks_lines = 0;
};

// Reads lines until done(stream) after a STATUS line, the deadline, or the end of the stream.
inline void read_stream(pt_test::LineClient& c, Stream& s, double timeout_s,
                        const std::function<bool(const Stream&)>& done) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::string line;
    c.set_timeout(2.0);
    while (std::chrono::steady_clock::now() < end && c.read_line(line)) {
        const auto j = nlohmann::json::parse(line);
        if (j["class"] == "TRACKS") {
            s.tracks[j["frame_id"].get<int>()] = j;
            ++s.tracks_lines;
        } else if (j["class"] == "ERROR") {
            s.errors.push_back(j);
        } else if (j["class"] == "STATUS") {
            s.last_status = j;
            if (done(s)) return;
        }
    }
}

// The offline runner's TRACKS lines of a capture, by frame id (the reference for the daemon).
inline std::map<int, nlohmann::json> offline_tracks(const SimCapture& cap,
                                                    const std::filesystem::path& dir) {
    const std::string out = (dir / "offline.jsonl").string();
    std::map<int, nlohmann::json> ref;
    if (pt_test::run_child(
            {pt_test::persontrack_bin(), "replay", cap.pcap, "--meta", cap.meta, "--out", out},
            (dir / "offline.log").string(), 120) != 0)
        return ref;
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
        auto j = nlohmann::json::parse(line);
        ref[j["frame_id"].get<int>()] = j;
    }
    return ref;
}

// Frames whose tracks differ (ids, or positions by more than 1 cm) between two runs.
inline int differing_frames(const std::map<int, nlohmann::json>& a,
                            const std::map<int, nlohmann::json>& b) {
    int differ = 0;
    for (const auto& [fid, ja] : a) {
        auto it = b.find(fid);
        if (it == b.end()) {
            ++differ;
            continue;
        }
        const auto &ta = ja["tracks"], &tb = it->second["tracks"];
        bool same = ta.size() == tb.size();
        for (size_t i = 0; same && i < ta.size(); ++i)
            same = ta[i]["id"] == tb[i]["id"] &&
                   std::abs(ta[i]["x"].get<double>() - tb[i]["x"].get<double>()) < 0.01 &&
                   std::abs(ta[i]["y"].get<double>() - tb[i]["y"].get<double>()) < 0.01;
        differ += !same;
    }
    return differ;
}

}  // namespace pt_rel
