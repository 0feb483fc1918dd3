// Test helper: a short simulated capture held in memory (packets + a metadata file) and a UDP
// sender choosing its own source address, to feed an in-process Daemon over loopback.
#pragma once

#include <spdlog/spdlog.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "persontrack/daemon/config.h"
#include "persontrack/daemon/daemon.h"
#include "persontrack/sim/sensor_model.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

namespace pt_test {

struct SimPackets {
    std::string meta;  // metadata JSON of the simulated sensor
    std::vector<persontrack::io::UdpDatagram> datagrams;
    size_t lidar_size = 0;
    uint64_t lidar_per_frame = 32;
    uint64_t lidar = 0, imu = 0;
    int frames = 0;
};

// The demo scenario's first frames (512x10, 32 lidar packets a frame), made once per count.
inline const SimPackets& sim_packets(int frames) {
    static std::map<int, SimPackets> made;
    auto it = made.find(frames);
    if (it != made.end()) return it->second;
    namespace sim = persontrack::sim;
    sim::Simulator s(
        sim::load_scenario((source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string()),
        1);
    SimPackets p;
    p.meta = (scratch_dir("sim-packets") / ("demo" + std::to_string(frames) + ".json")).string();
    std::ofstream(p.meta) << sim::metadata_json(s.info());
    p.lidar_size = s.format().lidar_packet_size;
    p.lidar_per_frame = uint64_t(s.info().columns_per_frame / s.info().columns_per_packet);
    p.frames = frames;
    sim::SimFrame f;
    for (int i = 0; i < frames; ++i) {
        s.frame(i, f);
        for (auto& d : s.datagrams(f)) {
            ++(d.payload.size() == p.lidar_size ? p.lidar : p.imu);
            p.datagrams.push_back(std::move(d));
        }
    }
    return made.emplace(frames, std::move(p)).first->second;
}

// Sends every datagram to dest (lidar and IMU ports), from source when given ("" = any), a
// frame's worth at a time with a pause so the receive buffer never overflows. Returns the
// number of datagrams sent; throws on a socket that cannot be opened or bound.
inline uint64_t send_packets(const SimPackets& p, const std::string& dest, uint16_t lidar_port,
                             uint16_t imu_port, const std::string& source = "") {
    namespace asio = boost::asio;
    using asio::ip::udp;
    asio::io_context io;
    const auto to = asio::ip::make_address(dest);
    udp::socket sock(io, to.is_v6() ? udp::v6() : udp::v4());
    if (!source.empty()) sock.bind(udp::endpoint(asio::ip::make_address(source), 0));
    uint64_t sent = 0, lidar_in_frame = 0;
    for (const auto& d : p.datagrams) {
        const bool lidar = d.payload.size() == p.lidar_size;
        boost::system::error_code ec;
        sock.send_to(asio::buffer(d.payload), udp::endpoint(to, lidar ? lidar_port : imu_port), 0,
                     ec);
        if (!ec) ++sent;
        if (lidar && ++lidar_in_frame % p.lidar_per_frame == 0)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return sent;
}

// An in-process daemon on loopback with free ports, plus the caller's extra keys.
inline persontrack::daemon::DaemonConfig loopback_config(
    const std::string& meta, const std::string& bind,
    std::vector<persontrack::daemon::Override> extra = {}) {
    spdlog::set_level(spdlog::level::warn);
    std::vector<persontrack::daemon::Override> o = {{"sensor.metadata", meta},
                                                    {"sensor.bind", bind},
                                                    {"sensor.lidar_port", "0"},
                                                    {"sensor.imu_port", "0"},
                                                    {"output.tcp.listen", "127.0.0.1:0"},
                                                    {"log.level", "warn"}};
    o.insert(o.end(), extra.begin(), extra.end());
    return persontrack::daemon::load_config("", o);
}

inline persontrack::daemon::DaemonOptions in_process() {
    persontrack::daemon::DaemonOptions o;
    o.handle_signals = false;
    return o;
}

// Polls the daemon's counters until done(snapshot) or timeout_s; returns the last snapshot.
template <class Done>
persontrack::daemon::DaemonSnapshot wait_snapshot(const persontrack::daemon::Daemon& d, Done done,
                                                  double timeout_s = 10) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    auto s = d.snapshot();
    while (!done(s) && std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        s = d.snapshot();
    }
    return s;
}

}  // namespace pt_test
