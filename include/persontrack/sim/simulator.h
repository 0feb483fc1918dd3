// The scene simulator: a scenario ray-cast through a real sensor's beams into scans, packets
// and truth. Library API for tests and benchmarks; `persontrack sim` writes the same to files.
//
//   auto sim = sim::Simulator(sim::load_scenario("tools/scenarios/baseline.yaml"), 1);
//   sim::SimFrame f;
//   for (int i = 0; i < sim.frame_count(); ++i) {
//       sim.frame(i, f);        // f.scan is what the decoder yields; f.truth the truth line
//       auto dgrams = sim.datagrams(f);  // lidar + IMU UDP payloads of that frame
//   }
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "persontrack/io/udp_datagram.h"
#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/packet_format.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/truth.h"

namespace persontrack::sim {

struct SimFrame {
    int index = 0;
    ouster::LidarScan scan;  // staggered, exactly what decoding this frame's packets gives
    FrameTruth truth;
    // Per pixel [row * w + col] of the staggered image: who was hit (0 = background or no
    // return) and the noise-free hit point in the sensor frame (0,0,0 for no return).
    std::vector<uint32_t> owner;
    std::vector<float> hit_xyz;  // 3 per pixel, metres
};

struct SimOptions {
    uint64_t seed = 1;
    uint32_t src_ip = 0x7f000002;                     // 127.0.0.2, the "sensor"
    uint32_t dst_ip = 0x7f000001;                     // 127.0.0.1
    uint64_t host_epoch_ns = 1797062400000000000ull;  // 2026-12-12T08:00:00Z; pcap times
};

class Simulator {
public:
    explicit Simulator(Scenario scenario, uint64_t seed = 1);
    Simulator(Scenario scenario, const SimOptions& options);
    ~Simulator();
    Simulator(Simulator&&) noexcept;
    Simulator& operator=(Simulator&&) noexcept;

    const Scenario& scenario() const;
    const ouster::SensorInfo& info() const;
    const ouster::PacketFormat& format() const;
    int frame_count() const;  // duration * frames per second
    double frame_period_s() const;

    // Simulates frame index (0-based) from scratch: frames are independent, so any frame can be
    // made directly, and the same scenario + seed + index gives identical bytes.
    void frame(int index, SimFrame& out);
    // Lidar packets of the frame and the IMU packets of its period, in capture-time order.
    std::vector<io::UdpDatagram> datagrams(const SimFrame& frame) const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

struct WriteResult {
    int frames = 0;
    uint64_t lidar_packets = 0, imu_packets = 0;
};

// `persontrack sim`: frames [0, frames) (all when frames < 0) to a pcap; truth/meta paths may be
// empty. Throws io::PcapError / std::runtime_error naming the file that cannot be written.
WriteResult write_simulation(Simulator& sim, const std::string& pcap_path,
                             const std::string& truth_path, const std::string& meta_path,
                             int frames = -1);

// A scenario with `sensors:`: per sensor a capture, metadata (and sensor-frame truth when
// truth_path is set) at sensor_file(path, serial); truth_path gets the site-frame truth
// (tools/scenarios-multi/README.md). meta_path empty: PCAP.json with the serial inserted.
struct SiteWriteResult {
    int frames = 0;
    std::vector<std::string> pcaps, metas;
    std::vector<WriteResult> per_sensor;
};
SiteWriteResult write_site_simulation(const Scenario& scenario, uint64_t seed,
                                      const std::string& pcap_path, const std::string& truth_path,
                                      const std::string& meta_path, int frames = -1);
// "dir/hall.truth.jsonl" -> "dir/hall.SERIAL.truth.jsonl" (the serial before the first dot).
std::string sensor_file(const std::string& path, const std::string& serial);

}  // namespace persontrack::sim
