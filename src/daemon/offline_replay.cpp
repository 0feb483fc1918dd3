// Capture -> ScanBatcher -> ScanPoints -> Pipeline -> TRACKS lines, with real-time pacing rules.
#include "persontrack/daemon/offline_replay.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>
#include <vector>

#include "persontrack/exit_codes.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/output/track_json.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/scan_points.h"

namespace persontrack::daemon {
namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

double seconds_since(Steady::time_point t0) {
    return std::chrono::duration<double>(Steady::now() - t0).count();
}

// Seconds since the replay started, on the wall clock or on a virtual one.
class PaceClock {
public:
    explicit PaceClock(bool virtual_time) : virtual_(virtual_time), start_(Steady::now()) {}
    double now() const { return virtual_ ? t_ : seconds_since(start_); }
    void wait_until(double t) {
        if (virtual_) {
            t_ = std::max(t_, t);
        } else if (t > now()) {
            std::this_thread::sleep_for(std::chrono::duration<double>(t - now()));
        }
    }
    void spent(double seconds) {  // work done; the wall clock has already moved on its own
        if (virtual_) t_ += seconds;
    }

private:
    bool virtual_;
    Steady::time_point start_;
    double t_ = 0;
};

struct PendingScan {
    ouster::LidarScan scan;
    uint64_t capture_ns = 0;  // capture time of the packet that completed the scan
    double arrival = 0;       // pacing-clock seconds at which the scan is complete
};

ouster::SensorInfo load_info(const std::string& meta) {
    if (!fs::exists(meta))
        throw ReplayError(meta + ": metadata not found (give --meta, or put X.json beside X.pcap)",
                          kExitNoInput);
    try {
        return ouster::load_metadata(meta);
    } catch (const ouster::MetadataError& e) {
        throw ReplayError(e.what(), kExitDataErr);
    } catch (const std::exception& e) {
        throw ReplayError(meta + ": " + e.what(), kExitDataErr);
    }
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string metadata_beside(const std::string& pcap_path) {
    return fs::path(pcap_path).replace_extension(".json").string();
}

ReplayStats run_offline_replay(const ReplayOptions& o, const ReplaySink& sink,
                               const ReplayProgress& progress) {
    if (!fs::exists(o.pcap_path)) throw ReplayError(o.pcap_path + ": no such file", kExitNoInput);
    const std::string meta = o.meta_path.empty() ? metadata_beside(o.pcap_path) : o.meta_path;
    const ouster::SensorInfo info = load_info(meta);
    if (info.columns_per_frame <= 0 || info.pixels_per_column <= 0)
        throw ReplayError(meta + ": no usable lidar mode / pixels_per_column", kExitDataErr);

    std::optional<io::PcapReader> reader;
    try {
        reader.emplace(o.pcap_path);
    } catch (const io::PcapError& e) {
        throw ReplayError(e.what(), kExitDataErr);
    }

    perception::PipelineParams params = o.params;
    if (o.frame_period_from_sensor && info.frames_per_second > 0)
        params.frame_period_s = 1.0f / float(info.frames_per_second);
    perception::Pipeline pipeline(params);
    ouster::ScanBatcher batcher(info);
    const ouster::XYZLut lut = ouster::make_xyz_lut(info);
    const int lidar_port = o.lidar_port > 0 ? o.lidar_port : info.udp_port_lidar;
    const size_t lidar_size = batcher.format().lidar_packet_size;

    const bool paced = o.rate > 0;
    PaceClock clock(o.virtual_clock);
    const auto wall0 = Steady::now();
    ReplayStats st;
    std::vector<double> durations;
    perception::ScanPoints points;
    double busy_until = 0;
    uint64_t first_capture_ns = 0;
    std::optional<PendingScan> pending;

    auto process = [&](PendingScan& p) {
        if (paced) clock.wait_until(std::max(busy_until, p.arrival));
        const auto t0 = Steady::now();
        perception::make_scan_points(p.scan, lut, info.pixel_shift_by_row, points);
        const perception::FrameResult result = pipeline.process(points);
        const double dur = seconds_since(t0);
        clock.spent(dur);
        busy_until = clock.now();
        durations.push_back(dur * 1e3);
        ++st.processed;
        // Live latency is scan complete -> result; at full speed that is the processing time.
        const double latency_ms =
            o.zero_latency ? 0.0 : (paced ? (busy_until - p.arrival) : dur) * 1e3;
        sink(result, output::tracks_line(result, p.capture_ns, latency_ms));
        if (progress) {
            st.wall_s = seconds_since(wall0);
            progress(st);
        }
    };

    // A scan is complete: process it now (full speed) or let it wait for the worker (paced).
    auto on_scan = [&](ouster::LidarScan& scan, uint64_t capture_ns) {
        ++st.scans;
        if (first_capture_ns == 0) first_capture_ns = capture_ns;
        const uint64_t since = capture_ns > first_capture_ns ? capture_ns - first_capture_ns : 0;
        st.capture_s = since * 1e-9;
        PendingScan next{std::move(scan), capture_ns, paced ? st.capture_s / o.rate : 0.0};
        if (!paced) {
            process(next);
            return;
        }
        if (pending) {
            if (busy_until <= next.arrival) {
                process(*pending);  // the worker was free before this scan arrived
            } else {
                ++st.skipped;  // still busy: the newest scan wins
            }
        }
        pending = std::move(next);
        // A scan that arrived while the worker was busy may still be taken at busy_until.
    };

    io::UdpDatagram d;
    ouster::LidarScan scan;
    uint64_t last_ts = 0;
    const auto limit_reached = [&] {
        return o.max_frames >= 0 && int64_t(st.scans) >= o.max_frames;
    };
    while (!limit_reached() && reader->next(d)) {
        ++st.datagrams;
        last_ts = std::max(last_ts, d.timestamp_ns);  // capture time never runs backwards here
        const bool lidar =
            d.dst_port == lidar_port || (o.lidar_port == 0 && d.dst_port != info.udp_port_imu &&
                                         d.payload.size() == lidar_size);
        if (!lidar) {
            ++st.other_packets;
            continue;
        }
        ++st.lidar_packets;
        if (batcher.add(d.payload.data(), d.payload.size(), scan)) on_scan(scan, last_ts);
    }
    while (!limit_reached() && batcher.flush(scan)) on_scan(scan, last_ts);  // all in flight
    if (pending) process(*pending);

    st.pcap = reader->counters();
    st.batcher = batcher.counters();
    st.processing_ms_median = median(durations);
    for (double v : durations) {
        st.processing_ms_total += v;
        st.processing_ms_max = std::max(st.processing_ms_max, v);
    }
    st.wall_s = seconds_since(wall0);
    return st;
}

}  // namespace persontrack::daemon
