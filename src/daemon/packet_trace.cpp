// Trace lines for packet anomalies (packet_trace.h); each kind through log_limited.
#include "packet_trace.h"

#include <string>

#include "persontrack/daemon/logging.h"

namespace persontrack::daemon {

void trace_packet_anomalies(const ouster::BatcherCounters& b, const ouster::BatcherCounters& a,
                            size_t size) {
    struct Kind {
        const char* key;
        uint64_t delta;
        const char* what;
    };
    const Kind kinds[] = {
        {"trace-wrong-size", a.wrong_size - b.wrong_size, "packet dropped: size fits no packet"},
        {"trace-bad-crc", a.bad_crc - b.bad_crc, "packet dropped: CRC64 mismatch"},
        {"trace-late", a.late_packets - b.late_packets,
         "packet dropped: late, its scan was already emitted"},
        {"trace-bad-mid", a.bad_measurement_id - b.bad_measurement_id,
         "columns dropped: measurement id past the frame width"},
        {"trace-invalid", a.invalid_columns - b.invalid_columns,
         "columns without the valid status bit"},
        {"trace-missed", a.missed_frames - b.missed_frames, "frame ids jumped over"},
    };
    for (const Kind& k : kinds)
        if (k.delta > 0)
            log_limited(spdlog::level::trace, k.key,
                        std::string(k.what) + " (" + std::to_string(k.delta) + " in a packet of " +
                            std::to_string(size) + " bytes)");
}

}  // namespace persontrack::daemon
