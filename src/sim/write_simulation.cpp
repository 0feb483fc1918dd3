// `persontrack sim` output: pcap (fragmented at MTU 1500), truth JSONL, metadata JSON.
#include <fstream>
#include <stdexcept>

#include "persontrack/io/pcap_writer.h"
#include "persontrack/sim/sensor_model.h"
#include "persontrack/sim/simulator.h"

namespace persontrack::sim {

WriteResult write_simulation(Simulator& sim, const std::string& pcap_path,
                             const std::string& truth_path, const std::string& meta_path,
                             int frames) {
    WriteResult res;
    if (!meta_path.empty()) {
        std::ofstream meta(meta_path, std::ios::binary);
        if (!meta) throw std::runtime_error(meta_path + ": cannot be written");
        meta << metadata_json(sim.info());
        if (!meta) throw std::runtime_error(meta_path + ": write failed");
    }
    std::ofstream truth;
    if (!truth_path.empty()) {
        truth.open(truth_path, std::ios::binary);
        if (!truth) throw std::runtime_error(truth_path + ": cannot be written");
    }
    io::PcapWriter pcap(pcap_path, 1500);
    const int n = frames < 0 ? sim.frame_count() : std::min(frames, sim.frame_count());
    SimFrame f;
    for (int i = 0; i < n; ++i) {
        sim.frame(i, f);
        for (const auto& d : sim.datagrams(f)) {
            pcap.write(d);
            (d.payload.size() == 48 ? res.imu_packets : res.lidar_packets)++;
        }
        if (truth.is_open()) truth << truth_line(f.truth) << '\n';
        res.frames++;
    }
    pcap.close();
    if (truth.is_open() && !truth.flush()) throw std::runtime_error(truth_path + ": write failed");
    return res;
}

}  // namespace persontrack::sim
