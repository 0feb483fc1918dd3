// `persontrack sensor-replay`: sends a capture's lidar and IMU packets over UDP with the
// capture's own pacing, as the sensor would (loopback in tests and the demo).
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "commands.h"
#include "persontrack/daemon/offline_replay.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/metadata.h"

namespace persontrack::cli {
namespace {

namespace asio = boost::asio;
using asio::ip::udp;
using Steady = std::chrono::steady_clock;

struct SensorReplayOptions {
    std::string pcap, dest, meta, rate = "1";
    int lidar_port = 7502, imu_port = 7503;
    bool loop = false, quiet = false;
};

int run_sensor_replay(const SensorReplayOptions& c) {
    double rate = 1.0;
    if (c.rate == "max") {
        rate = 0;
    } else {
        try {
            size_t used = 0;
            rate = std::stod(c.rate, &used);
            if (used != c.rate.size() || rate <= 0) throw std::invalid_argument(c.rate);
        } catch (const std::exception&) {
            std::cerr << "persontrack sensor-replay: --rate " << c.rate
                      << ": expected a number > 0 or max\n";
            return kExitUsage;
        }
    }
    // The capture's own ports tell lidar from IMU; without metadata, 48-byte packets are IMU.
    int cap_lidar = 0, cap_imu = 0;
    const std::string meta = c.meta.empty() ? daemon::metadata_beside(c.pcap) : c.meta;
    if (std::filesystem::exists(meta)) {
        try {
            const auto info = ouster::load_metadata(meta);
            cap_lidar = info.udp_port_lidar;
            cap_imu = info.udp_port_imu;
        } catch (const std::exception& e) {
            std::cerr << "persontrack sensor-replay: " << e.what() << "\n";
            return kExitDataErr;
        }
    } else if (!c.meta.empty()) {
        std::cerr << "persontrack sensor-replay: " << c.meta << ": no such file\n";
        return kExitNoInput;
    }

    asio::io_context io;
    udp::endpoint lidar_to, imu_to;
    std::optional<udp::socket> sock;
    try {
        udp::resolver resolver(io);
        const auto found = *resolver.resolve(c.dest, "0").begin();
        lidar_to = udp::endpoint(found.endpoint().address(), static_cast<uint16_t>(c.lidar_port));
        imu_to = udp::endpoint(found.endpoint().address(), static_cast<uint16_t>(c.imu_port));
        sock.emplace(io, lidar_to.protocol());
        sock->set_option(asio::socket_base::send_buffer_size(4 << 20));
    } catch (const std::exception& e) {
        std::cerr << "persontrack sensor-replay: --dest " << c.dest << ": " << e.what() << "\n";
        return kExitUsage;
    }

    uint64_t lidar = 0, imu = 0, errors = 0, skipped = 0;
    const auto wall0 = Steady::now();
    do {
        std::optional<io::PcapReader> reader;
        try {
            reader.emplace(c.pcap);
        } catch (const io::PcapError& e) {
            std::cerr << "persontrack sensor-replay: " << e.what() << "\n";
            return kExitDataErr;
        }
        io::UdpDatagram d;
        uint64_t first = 0;
        const auto t0 = Steady::now();
        while (reader->next(d)) {
            if (first == 0) first = d.timestamp_ns;
            if (rate > 0 && d.timestamp_ns > first)
                std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(static_cast<int64_t>(
                                                       (d.timestamp_ns - first) / rate)));
            bool is_imu = false;
            if (cap_lidar || cap_imu) {
                if (d.dst_port != cap_lidar && d.dst_port != cap_imu) {
                    ++skipped;  // neither stream of this sensor
                    continue;
                }
                is_imu = d.dst_port == cap_imu && d.dst_port != cap_lidar;
                if (cap_lidar == cap_imu) is_imu = d.payload.size() == ouster::kImuPacketSize;
            } else {
                is_imu = d.payload.size() == ouster::kImuPacketSize;
            }
            boost::system::error_code ec;
            sock->send_to(asio::buffer(d.payload), is_imu ? imu_to : lidar_to, 0, ec);
            if (ec)
                ++errors;
            else
                ++(is_imu ? imu : lidar);
        }
    } while (c.loop);
    if (!c.quiet)
        std::fprintf(stderr,
                     "sensor-replay: sent %llu lidar and %llu imu packets to %s (%llu skipped, "
                     "%llu send errors) in %.1f s\n",
                     (unsigned long long)lidar, (unsigned long long)imu, c.dest.c_str(),
                     (unsigned long long)skipped, (unsigned long long)errors,
                     std::chrono::duration<double>(Steady::now() - wall0).count());
    if (lidar == 0) {
        std::cerr << "persontrack sensor-replay: " << c.pcap << ": no lidar packet sent\n";
        return kExitDataErr;
    }
    return errors ? kExitIoErr : kExitOk;
}

}  // namespace

void add_sensor_replay(CLI::App& app, int& exit_code) {
    auto c = std::make_shared<SensorReplayOptions>();
    auto* cmd = app.add_subcommand(
        "sensor-replay", "Send a capture's packets over UDP with the sensor's ports and pacing");
    cmd->add_option("pcap", c->pcap, "Capture (.pcap)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--dest", c->dest, "Host to send to (e.g. 127.0.0.1 or ::1)")->required();
    cmd->add_option("--lidar-port", c->lidar_port, "Destination port of lidar packets")
        ->capture_default_str()
        ->check(CLI::Range(1, 65535));
    cmd->add_option("--imu-port", c->imu_port, "Destination port of IMU packets")
        ->capture_default_str()
        ->check(CLI::Range(1, 65535));
    cmd->add_option("--rate", c->rate, "Speed as a factor of capture time, or max")
        ->capture_default_str();
    cmd->add_option("--meta", c->meta, "Metadata telling the capture's ports (default X.json)");
    cmd->add_flag("--loop", c->loop, "Start over at the end of the capture");
    cmd->add_flag("-q,--quiet", c->quiet, "No summary on stderr");
    cmd->callback([c, &exit_code] { exit_code = run_sensor_replay(*c); });
}

}  // namespace persontrack::cli
