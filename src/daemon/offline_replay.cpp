// Capture -> ScanBatcher -> ScanPoints -> Pipeline -> TRACKS lines, with real-time pacing rules.
#include "persontrack/daemon/offline_replay.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>
#include <vector>

#include "persontrack/exit_codes.h"
#include "persontrack/numeric.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/metadata.h"
#include "scan_tracker.h"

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

// The capture and its description, checked before anything runs.
struct ReplayInput {
    ouster::SensorInfo info;
    std::optional<io::PcapReader> reader;

    explicit ReplayInput(const ReplayOptions& o) {
        if (!fs::exists(o.pcap_path))
            throw ReplayError(o.pcap_path + ": no such file", kExitNoInput);
        const std::string meta = o.meta_path.empty() ? metadata_beside(o.pcap_path) : o.meta_path;
        info = load_info(meta);
        if (info.columns_per_frame <= 0 || info.pixels_per_column <= 0)
            throw ReplayError(meta + ": no usable lidar mode / pixels_per_column", kExitDataErr);
        try {
            reader.emplace(o.pcap_path);
        } catch (const io::PcapError& e) {
            throw ReplayError(e.what(), kExitDataErr);
        }
    }
};

// One replay's state: scans from the batcher go to the tracker at once (full speed) or wait
// for the single worker the pacing clock models (paced).
class Replayer {
public:
    Replayer(const ReplayOptions& o, const ouster::SensorInfo& info, const ReplaySink& sink,
             const ReplayProgress& progress)
        : o_(o),
          sink_(sink),
          progress_(progress),
          tracker_(info, params_for_sensor(o.params, o.frame_period_from_sensor, info)),
          paced_(o.rate > 0),
          clock_(o.virtual_clock) {}

    // A scan is complete: process it now (full speed) or let it wait for the worker (paced).
    void on_scan(ouster::LidarScan& scan, uint64_t capture_ns) {
        ++st_.scans;
        if (first_capture_ns_ == 0) first_capture_ns_ = capture_ns;
        const uint64_t since = capture_ns > first_capture_ns_ ? capture_ns - first_capture_ns_ : 0;
        st_.capture_s = since * 1e-9;
        PendingScan next{std::move(scan), capture_ns, paced_ ? st_.capture_s / o_.rate : 0.0};
        if (!paced_) {
            process(next);
            return;
        }
        if (pending_) {
            if (busy_until_ <= next.arrival) {
                process(*pending_);  // the worker was free before this scan arrived
            } else {
                ++st_.skipped;  // still busy: the newest scan wins
            }
        }
        pending_ = std::move(next);
        // A scan that arrived while the worker was busy may still be taken at busy_until.
    }

    // The capture has ended: the scan still waiting is taken; the totals are summed up.
    ReplayStats finish() {
        if (pending_) process(*pending_);
        pending_.reset();
        st_.processing_ms_median = median(durations_);
        for (double v : durations_) {
            st_.processing_ms_total += v;
            st_.processing_ms_max = std::max(st_.processing_ms_max, v);
        }
        st_.wall_s = seconds_since(wall0_);
        return st_;
    }

    ReplayStats& stats() { return st_; }
    void add_imu(const ouster::ImuSample& s) { tracker_.add_imu(s); }

private:
    void process(PendingScan& p) {
        if (paced_) clock_.wait_until(std::max(busy_until_, p.arrival));
        const TrackedScan t = tracker_.track(p.scan, [&](double dur) {
            clock_.spent(dur);
            busy_until_ = clock_.now();
            // Live latency is scan complete -> result; at full speed that is the processing time.
            const double latency_ms =
                o_.zero_latency ? 0.0 : (paced_ ? (busy_until_ - p.arrival) : dur) * 1e3;
            return FrameStamp{p.capture_ns, latency_ms};  // TRACKS time: the capture's
        });
        durations_.push_back(t.processing_s * 1e3);
        ++st_.processed;
        sink_(t.result, t.line);
        if (progress_) {
            st_.wall_s = seconds_since(wall0_);
            progress_(st_);
        }
    }

    const ReplayOptions& o_;
    const ReplaySink& sink_;
    const ReplayProgress& progress_;
    ScanTracker tracker_;
    const bool paced_;
    PaceClock clock_;
    const Steady::time_point wall0_ = Steady::now();
    ReplayStats st_;
    std::vector<double> durations_;
    double busy_until_ = 0;
    uint64_t first_capture_ns_ = 0;
    std::optional<PendingScan> pending_;
};

}  // namespace

std::string metadata_beside(const std::string& pcap_path) {
    return fs::path(pcap_path).replace_extension(".json").string();
}

ReplayStats run_offline_replay(const ReplayOptions& o, const ReplaySink& sink,
                               const ReplayProgress& progress) {
    ReplayInput in(o);
    const ouster::SensorInfo& info = in.info;
    ouster::ScanBatcher batcher(info);
    Replayer replayer(o, info, sink, progress);
    ReplayStats& st = replayer.stats();
    const int lidar_port = o.lidar_port > 0 ? o.lidar_port : info.udp_port_lidar;
    const size_t lidar_size = batcher.format().lidar_packet_size;
    const ouster::ImuFormat imu_format = ouster::make_imu_format(info);
    std::vector<ouster::ImuSample> imu;

    io::UdpDatagram d;
    ouster::LidarScan scan;
    uint64_t last_ts = 0;
    const auto limit_reached = [&] {
        return o.max_frames >= 0 && int64_t(st.scans) >= o.max_frames;
    };
    while (!limit_reached() && in.reader->next(d)) {
        ++st.datagrams;
        last_ts = std::max(last_ts, d.timestamp_ns);  // capture time never runs backwards here
        const bool lidar =
            d.dst_port == lidar_port || (o.lidar_port == 0 && d.dst_port != info.udp_port_imu &&
                                         d.payload.size() == lidar_size);
        if (!lidar) {
            ++st.other_packets;
            if (d.dst_port == info.udp_port_imu &&
                ouster::parse_imu_samples(imu_format, d.payload.data(), d.payload.size(), imu))
                for (const ouster::ImuSample& s : imu) replayer.add_imu(s);
            continue;
        }
        ++st.lidar_packets;
        if (batcher.add(d.payload.data(), d.payload.size(), scan)) replayer.on_scan(scan, last_ts);
    }
    while (!limit_reached() && batcher.flush(scan)) replayer.on_scan(scan, last_ts);  // in flight
    st.pcap = in.reader->counters();
    st.batcher = batcher.counters();
    return replayer.finish();
}

}  // namespace persontrack::daemon
