// Structural packet checks: everything a real Ouster packet says about itself must agree.
#include "persontrack/ouster/packet_check.h"

#include <array>
#include <cmath>

namespace persontrack::ouster {

namespace {

constexpr uint32_t kEncoderTicks = 90112;               // encoder counts per rotation
constexpr std::array<int, 3> kWidths{512, 1024, 2048};  // columns per frame of every mode
// Column periods of every lidar mode (512x10; 1024x10 = 512x20; 2048x10 = 1024x20; 2048x20).
constexpr std::array<double, 4> kPeriods{1e9 / 5120, 1e9 / 10240, 1e9 / 20480, 1e9 / 40960};
constexpr double kPeriodTolerance = 0.25;  // measured/nominal column period (real: +-5 %)

// One packet's columns as read once.
struct Columns {
    int n = 0;
    std::array<uint64_t, 64> ts{};
    std::array<int, 64> id{};
    std::array<uint32_t, 64> status{};
    std::array<uint32_t, 64> encoder{};
    std::array<uint16_t, 64> frame{};
    std::array<bool, 64> valid{};
};

Columns read_columns(const PacketFormat& pf, const uint8_t* packet) {
    Columns c;
    c.n = std::min(pf.columns_per_packet, 64);
    for (int i = 0; i < c.n; ++i) {
        const uint8_t* col = nth_col(pf, i, packet);
        c.ts[i] = col_timestamp(pf, col);
        c.id[i] = col_measurement_id(pf, col);
        c.status[i] = col_status(pf, col);
        c.encoder[i] = col_encoder(pf, col);
        c.frame[i] = col_frame_id(pf, col);
        c.valid[i] = c.status[i] & 1u;
    }
    return c;
}

// LEGACY status words are all ones or all zeros; FW 2.2+ use bit 0 only (the rest reserved).
bool status_ok(const PacketFormat& pf, const Columns& c) {
    const bool legacy = pf.profile == LidarProfile::Legacy;
    for (int i = 0; i < c.n; ++i) {
        const uint32_t s = c.status[i];
        if (legacy ? (s != 0 && s != 0xffffffffu) : (s & ~1u) != 0) return false;
    }
    return true;
}

int first_valid(const Columns& c) {
    for (int i = 0; i < c.n; ++i)
        if (c.valid[i]) return i;
    return -1;
}

// Ids in sequence from the first valid column; invalid columns may be zero-filled.
bool ids_ok(const Columns& c, int& first_id) {
    const int i0 = first_valid(c);
    first_id = i0 < 0 ? c.id[0] : c.id[i0] - i0;
    if (first_id < 0) return false;
    for (int i = 0; i < c.n; ++i)
        if (c.id[i] != first_id + i && (c.valid[i] || c.id[i] != 0)) return false;
    return true;
}

// LEGACY: one frame id across the packet (invalid columns may carry 0).
bool frame_ids_ok(const Columns& c, uint16_t& frame) {
    const int i0 = first_valid(c);
    frame = c.frame[i0 < 0 ? 0 : i0];
    for (int i = 0; i < c.n; ++i)
        if (c.frame[i] != frame && (c.valid[i] || c.frame[i] != 0)) return false;
    return true;
}

// LEGACY: the width whose encoder step every valid column fits (0: none).
int encoder_width(const Columns& c, int width) {
    auto fits = [&](int w) {
        for (int i = 0; i < c.n; ++i)
            if (c.valid[i] && uint64_t(c.encoder[i]) != uint64_t(c.id[i]) * kEncoderTicks / w)
                return false;
        return true;
    };
    if (fits(width)) return width;
    for (int w : kWidths)
        if (w != width && fits(w)) return w;
    return 0;
}

bool near(double measured, double nominal) {
    return std::abs(measured / nominal - 1.0) <= kPeriodTolerance;
}

enum class Timing { Fits, OtherMode, Bad, Unknown };

// Timestamps rise one column period per column (measured over the valid columns); all zero
// (a firmware or timestamp mode without a clock) cannot be judged.
Timing timing(const Columns& c, double period, double& measured, uint64_t& ts0) {
    int first = -1, last = -1;
    bool nonzero = false;
    for (int i = 0; i < c.n; ++i) {
        if (!c.valid[i]) continue;
        if (first < 0) first = i;
        last = i;
        nonzero = nonzero || c.ts[i] != 0;
    }
    if (first < 0 || !nonzero) return Timing::Unknown;
    if (first == last) {
        measured = period;
        ts0 = c.ts[first] - uint64_t(std::llround(first * period));
        return Timing::Fits;
    }
    if (c.ts[last] <= c.ts[first]) return Timing::Bad;
    measured = double(c.ts[last] - c.ts[first]) / double(last - first);
    for (int i = first, prev = first; i <= last; ++i) {
        if (!c.valid[i] || i == first) continue;
        const double step = double(int64_t(c.ts[i] - c.ts[prev])) / double(i - prev);
        if (!near(step, measured)) return Timing::Bad;  // one column off the line
        prev = i;
    }
    ts0 = c.ts[first] - uint64_t(std::llround(first * measured));
    if (period > 0 && near(measured, period)) return Timing::Fits;
    for (double p : kPeriods)
        if (near(measured, p)) return Timing::OtherMode;
    return Timing::Bad;
}

}  // namespace

const char* reject_reason_name(PacketReject r) {
    switch (r) {
        case PacketReject::None:
            return "none";
        case PacketReject::Size:
            return "size";
        case PacketReject::PacketType:
            return "packet_type";
        case PacketReject::Status:
            return "status";
        case PacketReject::MeasurementId:
            return "measurement_id";
        case PacketReject::Encoder:
            return "encoder";
        case PacketReject::FrameId:
            return "frame_id";
        case PacketReject::Timestamp:
            return "timestamp";
        case PacketReject::Crc:
            return "crc";
        case PacketReject::Stream:
            return "stream";
        case PacketReject::kCount:
            break;
    }
    return "unknown";
}

double column_period_ns(const SensorInfo& info) {
    const double cols = double(info.columns_per_frame) * double(info.frames_per_second);
    return cols > 0 ? 1e9 / cols : 0;
}

PacketReject check_lidar_packet(const PacketFormat& pf, double period_ns, const uint8_t* packet,
                                size_t size, PacketSummary& out) {
    out = PacketSummary{};
    if (packet == nullptr || size != pf.lidar_packet_size || pf.columns_per_frame <= 0)
        return PacketReject::Size;
    const bool legacy = pf.profile == LidarProfile::Legacy;
    const LidarPacketHeader hdr = read_packet_header(pf, packet);
    if (!legacy && hdr.packet_type != 1) return PacketReject::PacketType;
    const Columns c = read_columns(pf, packet);
    if (!status_ok(pf, c)) return PacketReject::Status;
    if (!ids_ok(c, out.first_id)) return PacketReject::MeasurementId;
    out.frame_id = hdr.frame_id;
    uint16_t legacy_frame = 0;
    if (legacy && !frame_ids_ok(c, legacy_frame)) return PacketReject::FrameId;
    if (legacy) out.frame_id = legacy_frame;
    out.init_id = hdr.init_id;
    out.any_valid = first_valid(c) >= 0;
    const int enc_w = legacy ? encoder_width(c, pf.columns_per_frame) : pf.columns_per_frame;
    if (enc_w == 0) return PacketReject::Encoder;
    const Timing t = timing(c, period_ns, out.column_period_ns, out.timestamp0);
    if (t == Timing::Bad) return PacketReject::Timestamp;
    out.other_mode = enc_w != pf.columns_per_frame || t == Timing::OtherMode;
    // Ids past the width only from a sensor whose frames are wider (its own encoder/timing).
    const int max_w = out.other_mode ? (legacy ? enc_w : kWidths.back()) : pf.columns_per_frame;
    if (out.first_id + pf.columns_per_packet > max_w) return PacketReject::MeasurementId;
    return PacketReject::None;
}

}  // namespace persontrack::ouster
