// The worker's UDP and file outputs (daemon_sinks.h).
#include "daemon_sinks.h"

namespace persontrack::daemon {

void Sinks::configure(const OutputConfig& o) {
    if (!udp || o.udp.destinations != udp_config.destinations ||
        o.udp.max_datagram_bytes != udp_config.max_datagram_bytes ||
        o.udp.multicast_ttl != udp_config.multicast_ttl) {
        udp = std::make_unique<output::UdpPublisher>(output::UdpPublisherOptions{
            o.udp.destinations, static_cast<size_t>(o.udp.max_datagram_bytes),
            o.udp.multicast_ttl});
        udp_config = o.udp;
    }
    if (o.file.path != file_config.path || o.file.max_bytes != file_config.max_bytes ||
        o.file.keep != file_config.keep) {
        file.reset();
        if (!o.file.path.empty())
            file = std::make_unique<output::FileSink>(
                output::FileSinkOptions{o.file.path, o.file.max_bytes, o.file.keep});
        file_config = o.file;
    }
}

}  // namespace persontrack::daemon
