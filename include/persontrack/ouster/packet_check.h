// Structural validation of one lidar or IMU packet before it may touch a batcher's state: a
// real packet is self-consistent (column status words, measurement ids in sequence, LEGACY
// encoder counts = id x 90112 / width and one frame id, column timestamps one column period
// apart). Random datagrams of the sensor's size, or real ones with a field corrupted, are not.
#pragma once

#include <cstddef>
#include <cstdint>

#include "persontrack/ouster/packet_format.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

// Why a packet was rejected; None = it fits. One table (reject_reason_name) names them.
enum class PacketReject {
    None,
    Size,           // fits no packet of this metadata
    PacketType,     // FW 2.2+ header: packet_type is not 1 (lidar)
    Status,         // a column status word other than valid/invalid
    MeasurementId,  // ids out of sequence within the packet, or past the frame's width
    Encoder,        // LEGACY: encoder count != measurement id x 90112 / width
    FrameId,        // LEGACY: columns of one packet carry different frame ids
    Timestamp,      // column timestamps not one column period apart
    Crc,            // FW 3.x: CRC64 footer mismatch (once the stream is known to carry one)
    Stream,         // self-consistent but does not follow the stream (frame id, init_id, time)
    kCount
};
const char* reject_reason_name(PacketReject r);  // "size", "status", ... (STATUS keys)

// What a packet that passed says about itself, for the batcher's stream checks.
struct PacketSummary {
    uint32_t frame_id = 0;  // compared modulo 2^16 (FUSA ids too: frames never jump 32768)
    uint32_t init_id = 0;
    int first_id = 0;             // measurement id of column 0 (inferred if column 0 is invalid)
    bool any_valid = false;       // at least one column with status bit 0 set
    uint64_t timestamp0 = 0;      // column 0's timestamp (extrapolated); 0 when no valid column
    bool other_mode = false;      // self-consistent for another lidar mode than the metadata's
    double column_period_ns = 0;  // the packet's own (measured over >= 2 valid columns)
};

// Column period of the metadata's mode: 1 s / (frames per second x columns per frame).
double column_period_ns(const SensorInfo& info);

// Checks everything a packet says about itself (not the CRC, not how it follows the stream).
// period_ns: column_period_ns(info). A packet that is self-consistent for another standard
// width or column period (a sensor in another lidar mode) passes with summary.other_mode set.
PacketReject check_lidar_packet(const PacketFormat& pf, double period_ns, const uint8_t* packet,
                                size_t size, PacketSummary& summary);

}  // namespace persontrack::ouster
