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
#include "input_error.h"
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
    bool lidar_port_given = false;
};

// --dest as given: HOST, IPv4:PORT or [IPv6]:PORT; a bare IPv6 address has no port.
struct Dest {
    std::string host;
    int port = 0;  // 0: none given
};

Dest parse_dest(const std::string& text) {
    auto port_of = [&](const std::string& p) {
        size_t used = 0;
        int v = -1;
        try {
            v = std::stoi(p, &used);
        } catch (const std::exception&) {
        }
        if (p.empty() || used != p.size() || v < 1 || v > 65535)
            throw CliError(Problem::BadArgument, "--dest " + text,
                           "expected HOST, HOST:PORT or [IPv6]:PORT with PORT 1..65535 (or give "
                           "the port with --lidar-port)");
        return v;
    };
    if (!text.empty() && text.front() == '[') {
        const size_t close = text.find(']');
        if (close == std::string::npos || (close + 1 < text.size() && text[close + 1] != ':'))
            port_of("");  // says how it should look
        Dest d{text.substr(1, close - 1), 0};
        if (close + 1 < text.size()) d.port = port_of(text.substr(close + 2));
        return d;
    }
    const size_t colon = text.find(':');
    if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
        return {text, 0};  // a name, an IPv4 address or a bare IPv6 address
    return {text.substr(0, colon), port_of(text.substr(colon + 1))};
}

double parse_rate(const std::string& text) {
    if (text == "max") return 0;
    try {
        size_t used = 0;
        const double rate = std::stod(text, &used);
        if (used == text.size() && rate > 0) return rate;
    } catch (const std::exception&) {
    }
    throw CliError(Problem::BadArgument, "--rate " + text, "expected a number > 0 or max");
}

// The capture's own ports tell lidar from IMU; without metadata, 48-byte packets are IMU.
std::pair<int, int> capture_ports(const SensorReplayOptions& c) {
    const std::string meta = c.meta.empty() ? daemon::metadata_beside(c.pcap) : c.meta;
    if (!std::filesystem::exists(meta)) {
        if (!c.meta.empty()) throw CliError(Problem::MissingMetadata, c.meta, "no such file");
        return {0, 0};
    }
    const auto info = ouster::load_metadata(meta);
    return {info.udp_port_lidar, info.udp_port_imu};
}

struct Sent {
    uint64_t lidar = 0, imu = 0, errors = 0, skipped = 0;
};

// One pass over the capture, paced by its timestamps divided by rate (0: no waiting).
void send_capture(const SensorReplayOptions& c, double rate, std::pair<int, int> cap,
                  udp::socket& sock, const udp::endpoint& lidar_to, const udp::endpoint& imu_to,
                  Sent& n) {
    io::PcapReader reader(c.pcap);
    io::UdpDatagram d;
    uint64_t first = 0;
    const auto t0 = Steady::now();
    const auto [cap_lidar, cap_imu] = cap;
    while (reader.next(d)) {
        if (first == 0) first = d.timestamp_ns;
        if (rate > 0 && d.timestamp_ns > first)
            std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(static_cast<int64_t>(
                                                   (d.timestamp_ns - first) / rate)));
        bool is_imu = false;
        if (cap_lidar || cap_imu) {
            if (d.dst_port != cap_lidar && d.dst_port != cap_imu) {
                ++n.skipped;  // neither stream of this sensor
                continue;
            }
            is_imu = d.dst_port == cap_imu && d.dst_port != cap_lidar;
            if (cap_lidar == cap_imu) is_imu = d.payload.size() == ouster::kImuPacketSize;
        } else {
            is_imu = d.payload.size() == ouster::kImuPacketSize;
        }
        boost::system::error_code ec;
        sock.send_to(asio::buffer(d.payload), is_imu ? imu_to : lidar_to, 0, ec);
        if (ec)
            ++n.errors;
        else
            ++(is_imu ? n.imu : n.lidar);
    }
}

int run_sensor_replay(const SensorReplayOptions& c) {
    try {
        const double rate = parse_rate(c.rate);
        const Dest dest = parse_dest(c.dest);
        if (dest.port && c.lidar_port_given && dest.port != c.lidar_port)
            throw CliError(Problem::BadArgument, "--dest " + c.dest,
                           "names port " + std::to_string(dest.port) + " but --lidar-port says " +
                               std::to_string(c.lidar_port) + ": give the port once");
        const int lidar_port = dest.port ? dest.port : c.lidar_port;
        if (!std::filesystem::exists(c.pcap)) throw CliError(Problem::MissingInput, c.pcap);
        const std::pair<int, int> cap = capture_ports(c);

        asio::io_context io;
        udp::endpoint lidar_to, imu_to;
        std::optional<udp::socket> sock;
        try {
            udp::resolver resolver(io);
            const auto found = *resolver.resolve(dest.host, "0").begin();
            lidar_to = udp::endpoint(found.endpoint().address(), static_cast<uint16_t>(lidar_port));
            imu_to = udp::endpoint(found.endpoint().address(), static_cast<uint16_t>(c.imu_port));
            sock.emplace(io, lidar_to.protocol());
            sock->set_option(asio::socket_base::send_buffer_size(4 << 20));
        } catch (const boost::system::system_error& e) {
            throw CliError(Problem::BadArgument, "--dest " + c.dest, e.what());
        }

        Sent n;
        const auto wall0 = Steady::now();
        do {
            send_capture(c, rate, cap, *sock, lidar_to, imu_to, n);
        } while (c.loop);
        if (!c.quiet)
            std::fprintf(stderr,
                         "sensor-replay: sent %llu lidar and %llu imu packets to %s (%llu "
                         "skipped, %llu send errors) in %.1f s\n",
                         (unsigned long long)n.lidar, (unsigned long long)n.imu, c.dest.c_str(),
                         (unsigned long long)n.skipped, (unsigned long long)n.errors,
                         std::chrono::duration<double>(Steady::now() - wall0).count());
        if (n.lidar == 0) throw CliError(Problem::NoLidarPackets, c.pcap, "no lidar packet sent");
        if (n.errors)
            throw CliError(Problem::WriteFailed, "--dest " + c.dest,
                           std::to_string(n.errors) + " packets could not be sent");
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("sensor-replay", std::current_exception(), c.pcap);
    }
}

}  // namespace

void add_sensor_replay(CLI::App& app, int& exit_code) {
    auto c = std::make_shared<SensorReplayOptions>();
    auto* cmd = app.add_subcommand(
        "sensor-replay", "Send a capture's packets over UDP with the sensor's ports and pacing");
    cmd->add_option("pcap", c->pcap, "Capture (.pcap)")->required();
    cmd->add_option("--dest", c->dest,
                    "Where to send: HOST, HOST:PORT or [IPv6]:PORT (PORT: the lidar port), e.g. "
                    "127.0.0.1, 127.0.0.1:7502, ::1, [::1]:7502")
        ->required();
    auto* lidar =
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
    cmd->callback([c, lidar, &exit_code] {
        c->lidar_port_given = lidar->count() > 0;
        exit_code = run_sensor_replay(*c);
    });
}

}  // namespace persontrack::cli
