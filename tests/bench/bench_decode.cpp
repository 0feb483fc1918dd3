// Decode benchmarks: batching one scan's packets and its Cartesian conversion, as medians.
// Anchor (issue 2): Ouster SDK 0.13.1 -O2 needs ~0.20 ms to batch the 64 packets of a 32x1024
// scan (3.2 us a packet) and ~0.06 ms for cartesian on one core of this machine class.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "../ouster/packet_builder.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/ouster/xyz_lut.h"

using namespace persontrack;
using namespace persontrack::ouster;

namespace {

const std::string kSamples = std::string(PT_SHARED_DIR) + "/ouster-samples/";

struct Capture {
    SensorInfo info;
    std::vector<std::vector<uint8_t>> packets;  // one frame's lidar packets
};

// The real capture when ../shared is there, else generated packets of the same layout.
Capture load(const std::string& base, LidarProfile profile, int h) {
    Capture c;
    const std::string pcap = kSamples + base + ".pcap";
    if (std::filesystem::exists(pcap)) {
        c.info = load_metadata(kSamples + base + ".json");
        const size_t size = make_packet_format(c.info).lidar_packet_size;
        io::PcapReader r(pcap);
        io::UdpDatagram d;
        while (r.next(d))
            if (d.dst_port == c.info.udp_port_lidar && d.payload.size() == size)
                c.packets.push_back(d.payload);
        return c;
    }
    c.info.udp_profile_lidar = profile;
    c.info.pixels_per_column = h;
    c.info.columns_per_frame = 1024;
    c.info.pixel_shift_by_row.assign(h, 0);
    c.info.beam_altitude_angles.assign(h, 0.0);
    c.info.beam_azimuth_angles.assign(h, 0.0);
    const PacketFormat pf = make_packet_format(c.info);
    for (int m = 0; m < 1024; m += 16) {
        pt_test::PacketSpec s;
        s.first_col = m;
        c.packets.push_back(pt_test::build_packet(pf, s));
    }
    return c;
}

// Moves a frame's packets to frame_id f so the batcher sees a new frame every iteration.
void set_frame(const PacketFormat& pf, std::vector<std::vector<uint8_t>>& packets, uint16_t f) {
    for (auto& p : packets) {
        if (pf.profile == LidarProfile::Legacy) {
            for (int i = 0; i < pf.columns_per_packet; ++i)
                std::memcpy(&p[size_t(i) * pf.col_size + 10], &f, 2);
        } else {
            std::memcpy(&p[2], &f, 2);
        }
    }
}

void batch_scan(benchmark::State& state, const std::string& base, LidarProfile profile, int h) {
    Capture c = load(base, profile, h);
    ScanBatcher batcher(c.info);
    LidarScan out;
    uint16_t frame = 0;
    int64_t scans = 0;
    for (auto _ : state) {
        set_frame(batcher.format(), c.packets, ++frame);
        for (const auto& p : c.packets) scans += batcher.add(p.data(), p.size(), out);
        benchmark::DoNotOptimize(out.range.data());
    }
    if (scans != int64_t(state.iterations())) state.SkipWithError("a scan was not completed");
    state.counters["packets/s"] =
        benchmark::Counter(double(c.packets.size()), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["s/packet"] =
        benchmark::Counter(double(c.packets.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

template <typename T>
void cartesian_scan(benchmark::State& state, const std::string& base, LidarProfile profile, int h) {
    Capture c = load(base, profile, h);
    ScanBatcher batcher(c.info);
    LidarScan scan;
    for (const auto& p : c.packets) batcher.add(p.data(), p.size(), scan);
    const XYZLut lut = make_xyz_lut(c.info);
    std::vector<T> xyz;
    for (auto _ : state) {
        cartesian(scan, lut, xyz);
        benchmark::DoNotOptimize(xyz.data());
        benchmark::ClobberMemory();
    }
}

void cartesian_f64(benchmark::State& st, const std::string& base, LidarProfile p, int h) {
    cartesian_scan<double>(st, base, p, h);
}
void cartesian_f32(benchmark::State& st, const std::string& base, LidarProfile p, int h) {
    cartesian_scan<float>(st, base, p, h);
}

}  // namespace

// Time per iteration = one full 1024-column scan.
BENCHMARK_CAPTURE(batch_scan, legacy_32x1024, "OS-1-32-G_v2.1.1_1024x10", LidarProfile::Legacy, 32)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(batch_scan, dual_32x1024, "OS-0-32-U1_v2.2.0_1024x10",
                  LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL, 32)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(batch_scan, single_128x1024, "OS-2-128-U1_v2.3.0_1024x10",
                  LidarProfile::RNG19_RFL8_SIG16_NIR16, 128)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(batch_scan, low_128x1024, "OS-0-128-U1_v2.3.0_1024x10",
                  LidarProfile::RNG15_RFL8_NIR8, 128)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(cartesian_f64, legacy_32x1024, "OS-1-32-G_v2.1.1_1024x10", LidarProfile::Legacy,
                  32)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(cartesian_f32, legacy_32x1024, "OS-1-32-G_v2.1.1_1024x10", LidarProfile::Legacy,
                  32)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
