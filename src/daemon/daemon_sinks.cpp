// The worker's UDP and file outputs (daemon_sinks.h).
#include "daemon_sinks.h"

namespace persontrack::daemon {

void Sinks::configure(const OutputConfig& o, const std::string& version) {
    const bool new_udp = !udp_ || o.udp.destinations != udp_config_.destinations ||
                         o.udp.max_datagram_bytes != udp_config_.max_datagram_bytes ||
                         o.udp.multicast_ttl != udp_config_.multicast_ttl;
    if (new_udp)
        udp_ = std::make_unique<output::UdpPublisher>(output::UdpPublisherOptions{
            o.udp.destinations, static_cast<size_t>(o.udp.max_datagram_bytes),
            o.udp.multicast_ttl});
    udp_config_ = o.udp;
    const bool new_file = o.file.path != file_config_.path ||
                          o.file.max_bytes != file_config_.max_bytes ||
                          o.file.keep != file_config_.keep;
    if (new_file) {
        file_.reset();
        if (!o.file.path.empty())
            file_ = std::make_unique<output::FileSink>(
                output::FileSinkOptions{o.file.path, o.file.max_bytes, o.file.keep, version});
        file_config_ = o.file;
    }
    const bool changed = version != version_;
    version_ = version;
    if (new_udp || changed) send_version(Clock::now());  // new destinations learn it first
    if (changed && file_ && !new_file) file_->set_header(version);
}

void Sinks::set_version(const std::string& version) {
    if (version == version_) return;
    version_ = version;
    send_version(Clock::now());
    if (file_) file_->set_header(version);
}

void Sinks::tick(Clock::time_point now) {
    if (udp_config_.version_interval_s > 0 && now >= next_version_) send_version(now);
}

void Sinks::send_version(Clock::time_point now) {
    if (udp_) udp_->send_line(version_);
    next_version_ = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(udp_config_.version_interval_s));
}

void Sinks::line(const std::string& line) {
    if (udp_) udp_->send_line(line);
    if (file_) file_->write(line);
}

void Sinks::frame(const perception::FrameResult& result, const std::string& line, uint64_t time_ns,
                  double latency_ms) {
    if (file_) file_->write(line);
    if (udp_) udp_->send_frame(result, time_ns, latency_ms);
    if (file_) file_->flush();
}

void Sinks::flush() {
    if (file_) file_->flush();
}

}  // namespace persontrack::daemon
