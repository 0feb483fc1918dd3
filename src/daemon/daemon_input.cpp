// The input thread: UDP sockets (or a paced capture) -> ScanBatcher -> newest-wins scan queue.
// Nothing here waits for the pipeline or a client.
#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <chrono>
#include <filesystem>
#include <thread>

#include "daemon_state.h"
#include "packet_trace.h"
#include "persontrack/daemon/logging.h"
#include "persontrack/daemon/metadata_source.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/imu_packet.h"

namespace persontrack::daemon {
namespace {

int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Steady::now().time_since_epoch())
        .count();
}

}  // namespace

void Daemon::State::start_input() {
    batcher = std::make_unique<ouster::ScanBatcher>(info);
    imu_format = ouster::make_imu_format(info);
    batcher_generation = info_generation;
    last_packet_ns = steady_ns();
    if (!options.replay_path.empty()) {
        input_thread = std::thread([this] {
            name_thread("pt-input");
            replay_loop();
        });
        return;
    }
    io::UdpReceiverOptions o;
    o.bind = config.sensor.bind;
    o.multicast_group = config.sensor.multicast_group;
    o.source_filter = config.sensor.source_filter;
    o.receive_buffer_bytes = config.sensor.receive_buffer_bytes;
    o.reuse_port = config.sensor.reuse_port || !config.sensor.multicast_group.empty();
    o.port = config.sensor.lidar_port;
    const bool shared_port =
        config.sensor.lidar_port != 0 && config.sensor.lidar_port == config.sensor.imu_port;
    try {
        // One socket when both streams share a port: datagrams of the IMU size are IMU packets.
        lidar_rx = std::make_unique<io::UdpReceiver>(
            io_in, o, [this, shared_port](const uint8_t* d, size_t n, uint64_t t) {
                if (shared_port && n == imu_format.packet_size)
                    on_imu(d, n);
                else
                    on_lidar(d, n, t);
            });
        if (!shared_port) {
            o.port = config.sensor.imu_port;
            imu_rx = std::make_unique<io::UdpReceiver>(
                io_in, o, [this](const uint8_t* d, size_t n, uint64_t) { on_imu(d, n); });
        }
    } catch (const io::UdpPortInUse& e) {
        throw DaemonError(std::string(e.what()) +
                              " (another persontrackd? set sensor.reuse_port: true to share it)",
                          kExitIoErr);
    } catch (const std::exception& e) {
        throw DaemonError(e.what(), kExitIoErr);
    }
    if (lidar_rx->receive_buffer_short())
        spdlog::warn(
            "receive buffer: asked for {} bytes, the kernel gave {}; raise net.core.rmem_max "
            "(install systemd/99-persontrack.conf in /etc/sysctl.d) or packets may be lost",
            config.sensor.receive_buffer_bytes, lidar_rx->receive_buffer_granted());
    spdlog::info("receiving lidar on {}:{}, imu on {}:{}{}", config.sensor.bind, lidar_rx->port(),
                 config.sensor.bind, imu_rx ? imu_rx->port() : lidar_rx->port(),
                 config.sensor.multicast_group.empty()
                     ? std::string()
                     : " (multicast " + config.sensor.multicast_group + ")");
    counters_timer = std::make_unique<boost::asio::steady_timer>(io_in);
    publish_counters_tick();
    io_in_work.emplace(io_in.get_executor());
    input_thread = std::thread([this] {
        name_thread("pt-input");
        io_in.run();
    });
}

void Daemon::State::on_imu(const uint8_t* data, size_t size) {
    const bool ok = ouster::imu_packet_plausible(imu_format, data, size) &&
                    ouster::parse_imu_samples(imu_format, data, size, imu_scratch);
    std::lock_guard<std::mutex> lock(input_mutex);
    ++(ok ? input.imu_packets : input.imu_bad);
    if (!ok) return;
    for (const ouster::ImuSample& sample : imu_scratch) {
        if (imu_samples.size() >= 512)  // a stalled worker: keep the newest second of samples
            imu_samples.erase(imu_samples.begin(), imu_samples.begin() + 256);
        imu_samples.push_back(sample);
    }
}

void Daemon::State::on_lidar(const uint8_t* data, size_t size, uint64_t rx_ns) {
    last_packet_ns = steady_ns();
    const bool tracing = spdlog::should_log(spdlog::level::trace);  // log.level: trace
    const ouster::BatcherCounters before =
        tracing ? batcher->counters() : ouster::BatcherCounters{};
    const bool done = batcher->add(data, size, scratch);
    const auto& c = batcher->counters();
    if (tracing) trace_packet_anomalies(before, c, size);
    if (done) check_lidar_mode(c);
    if (done && !mode_check.mismatched) {
        ScanItem item;
        item.scan = std::move(scratch);
        item.complete_host_ns = rx_ns;
        item.complete = Steady::now();
        item.generation = batcher_generation;
        queue.push(std::move(item));
    }
    if (c.wrong_size != seen_wrong_size) {
        if (!mismatch_reported) {  // reported once; STATUS keeps counting
            mismatch_reported = true;
            const std::string msg =
                "metadata mismatch: " + ouster::size_mismatch_message(c, batcher->format()) +
                " (metadata: " + metadata_from + ")";
            log_limited(spdlog::level::err, "metadata-mismatch", msg);
            post_error(msg);
        }
        seen_wrong_size = c.wrong_size;
    }
    // FW 2.x+ says so with init_id; LEGACY packets only show frame ids jumping back.
    const uint64_t restarts = c.init_id_changes + c.frame_id_resets;
    if (restarts != seen_init_changes) {
        seen_init_changes = restarts;
        log_limited(spdlog::level::warn, "sensor-restart",
                    "sensor restarted (init_id changed or frame ids reset): resetting the "
                    "background and tracks");
        reset_requested = true;
        if (!config.sensor.host.empty() && !refetching.exchange(true)) {
            if (refetch_thread.joinable()) refetch_thread.join();
            refetch_thread = std::thread([this] {
                std::string from;
                try {
                    auto fresh = obtain_metadata(config.sensor, from);
                    boost::asio::post(io_in, [this, fresh, from] {
                        metadata_from = from;
                        apply_new_info(fresh);
                    });
                } catch (const std::exception& e) {
                    log_limited(spdlog::level::err, "metadata-refetch",
                                std::string("metadata refetch after sensor restart: ") + e.what());
                }
                refetching = false;
            });
        }
    }
    publish_input_counters();
}

// Same-size packets of another lidar mode: said once, such scans are not processed, and the
// first scan that fits again resets background and tracks (they were built on wrong geometry).
void Daemon::State::check_lidar_mode(const ouster::BatcherCounters& c) {
    const ouster::ModeVerdict v = ouster::check_mode(mode_check, scratch, c, info);
    if (!v.error.empty()) {
        log_limited(spdlog::level::err, "mode-mismatch",
                    v.error + "; metadata from " + metadata_from);
        post_error(v.error);
    }
    if (v.recovered) {
        log_limited(spdlog::level::info, "mode-recovered",
                    "lidar mode: the stream fits the metadata (" + info.lidar_mode +
                        ") again; resetting the background and tracks");
        reset_requested = true;
    }
}

void Daemon::State::publish_input_counters() {
    ouster::BatcherCounters sum = batcher_base;
    ouster::add_counters(sum, batcher->counters());
    const uint64_t filtered =
        (lidar_rx ? lidar_rx->counters().filtered : 0) + (imu_rx ? imu_rx->counters().filtered : 0);
    std::lock_guard<std::mutex> lock(input_mutex);
    input.batcher = sum;
    input.filtered = filtered;
    input.mode_mismatch_scans = mode_check.mismatched_scans;
}

void Daemon::State::publish_counters_tick() {
    counters_timer->expires_after(std::chrono::milliseconds(200));
    counters_timer->async_wait([this](const boost::system::error_code& ec) {
        if (ec || stopping) return;
        publish_input_counters();
        flush_limited_logs();  // "repeated N times" lines of conditions that have stopped
        publish_counters_tick();
    });
}

void Daemon::State::replace_batcher(const ouster::SensorInfo& fresh) {
    publish_input_counters();
    {
        std::lock_guard<std::mutex> lock(input_mutex);
        batcher_base = input.batcher;
    }
    batcher = std::make_unique<ouster::ScanBatcher>(fresh);
    imu_format = ouster::make_imu_format(fresh);
    mode_check.seen_bad_ids = 0;  // the new batcher counts from zero
    mode_check.seen_wide = 0;
    mode_check.narrow_run = 0;
    seen_wrong_size = 0;
    seen_init_changes = 0;
}

// On the input thread: a new description (sensor restart) replaces the batcher; the worker
// picks the new geometry up by generation.
void Daemon::State::apply_new_info(const ouster::SensorInfo& fresh) {
    {
        std::lock_guard<std::mutex> lock(info_mutex);
        info = fresh;
        ++info_generation;
        batcher_generation = info_generation;
    }
    replace_batcher(fresh);
    mismatch_reported = false;
    mode_check.mismatched = false;  // judged afresh against the new metadata
    log_limited(spdlog::level::info, "metadata-reloaded",
                "metadata reloaded from " + metadata_from + ": " + fresh.prod_line + " " +
                    fresh.lidar_mode);
    std::lock_guard<std::mutex> lock(version_mutex);
    version = daemon_version_line(fresh, config.pipeline.preset, config.site);
}

// Replay: the capture's packets at their capture pacing (times rate), through on_lidar like
// live packets; the batcher restarts at each loop so repeated frame ids are not "late".
void Daemon::State::replay_loop() {
    const size_t lidar_size = batcher->format().lidar_packet_size;
    do {
        std::optional<io::PcapReader> reader;
        try {
            reader.emplace(options.replay_path);
        } catch (const std::exception& e) {
            spdlog::error("replay: {}", e.what());
            break;
        }
        io::UdpDatagram d;
        uint64_t first_ts = 0;
        const auto t0 = Steady::now();
        while (!stopping && reader->next(d)) {
            if (first_ts == 0) first_ts = d.timestamp_ns;
            if (options.replay_rate > 0 && d.timestamp_ns > first_ts) {
                const auto due = t0 + std::chrono::nanoseconds(static_cast<int64_t>(
                                          (d.timestamp_ns - first_ts) / options.replay_rate));
                while (!stopping && Steady::now() < due)
                    std::this_thread::sleep_until(
                        std::min(due, Steady::now() + std::chrono::milliseconds(50)));
            }
            const bool lidar = d.dst_port == info.udp_port_lidar ||
                               (d.dst_port != info.udp_port_imu && d.payload.size() == lidar_size);
            if (lidar)
                on_lidar(d.payload.data(), d.payload.size(), host_ns());
            else if (d.payload.size() == imu_format.packet_size)
                on_imu(d.payload.data(), d.payload.size());
        }
        if (batcher->flush(scratch)) {
            ScanItem item;
            item.scan = std::move(scratch);
            item.complete_host_ns = host_ns();
            item.complete = Steady::now();
            item.generation = batcher_generation;
            queue.push(std::move(item));
        }
        publish_input_counters();
        if (options.replay_loop && !stopping) replace_batcher(info);
    } while (options.replay_loop && !stopping);
    replay_done = true;
    log_limited(spdlog::level::info, "replay-finished",
                "replay of " + options.replay_path + " finished");
}

}  // namespace persontrack::daemon
