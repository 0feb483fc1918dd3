// Scan batching: packets -> LidarScan by frame_id, decoding straight from packet bytes into the
// structure-of-arrays image; no allocation per packet.
#include "persontrack/ouster/scan_batcher.h"

#include <algorithm>
#include <array>
#include <boost/endian/conversion.hpp>
#include <cstring>
#include <iterator>
#include <type_traits>
#include <utility>

namespace persontrack::ouster {

namespace {

inline uint32_t load32(const uint8_t* p) { return boost::endian::load_little_u32(p); }
inline uint16_t load16(const uint8_t* p) { return boost::endian::load_little_u16(p); }

// Pointers to one image row, offset to the first column being written.
struct Row {
    uint32_t* range;
    uint32_t* range2;
    uint16_t* signal;
    uint16_t* signal2;
    uint8_t* refl;
    uint8_t* refl2;
    uint16_t* nir;
    uint8_t* flags;
    uint8_t* flags2;
};

Row row_at(LidarScan& s, size_t i) {
    const bool dual = !s.range2.empty();
    return {s.range.data() + i,
            dual ? s.range2.data() + i : nullptr,
            s.signal.data() + i,
            dual ? s.signal2.data() + i : nullptr,
            s.reflectivity.data() + i,
            dual ? s.reflectivity2.data() + i : nullptr,
            s.near_ir.data() + i,
            s.flags.data() + i,
            dual ? s.flags2.data() + i : nullptr};
}

// A field through the profile's layout table; the layout is a compile-time constant, so this
// folds into the same loads and masks as hand-written code. 0 when the profile has no such field.
template <LidarProfile P, FieldLayout ChannelLayout::*M>
inline uint32_t field(const uint8_t* p) {
    constexpr FieldLayout F = channel_layout(P).*M;
    static_assert(F.bytes <= 2 || F.bytes == 4, "a field of the profile");
    if constexpr (F.bytes == 0) return 0;
    const uint32_t v = F.bytes == 4   ? load32(p + F.offset)
                       : F.bytes == 2 ? load16(p + F.offset)
                                      : p[F.offset];
    return ((v >> F.shift) & F.mask) << F.scale;
}

// One pixel's channel block -> element x of row r (packet_format.h's layout table, checked
// against the SDK digests).
template <LidarProfile P>
inline void decode_px(const uint8_t* p, const Row& r, int x) {
    using L = ChannelLayout;
    constexpr const ChannelLayout& layout = channel_layout(P);
    r.range[x] = field<P, &L::range>(p);
    r.flags[x] = uint8_t(field<P, &L::flags>(p));
    r.refl[x] = uint8_t(field<P, &L::reflectivity>(p));
    r.nir[x] = uint16_t(field<P, &L::near_ir>(p));  // 0 in profiles without NEAR_IR
    r.signal[x] = uint16_t(field<P, &L::signal>(p));
    if constexpr (layout.dual()) {
        r.range2[x] = field<P, &L::range2>(p);
        r.flags2[x] = uint8_t(field<P, &L::flags2>(p));
        r.refl2[x] = uint8_t(field<P, &L::reflectivity2>(p));
        r.signal2[x] = uint16_t(field<P, &L::signal2>(p));
    }
}

// All columns of a packet valid and consecutive: decode row by row so writes are contiguous.
template <LidarProfile P>
void decode_block(const PacketFormat& pf, const uint8_t* first_col, LidarScan& s, int m0) {
    const int ncols = pf.columns_per_packet;
    const size_t col_size = pf.col_size, ch = pf.channel_data_size;
    const uint8_t* base = first_col + pf.col_header_size;
    for (int px = 0; px < pf.pixels_per_column; ++px) {
        const Row r = row_at(s, size_t(px) * s.w + m0);
        const uint8_t* p = base + px * ch;
        for (int x = 0; x < ncols; ++x) decode_px<P>(p + x * col_size, r, x);
    }
}

template <LidarProfile P>
void decode_column(const PacketFormat& pf, const uint8_t* col, LidarScan& s, int m) {
    const uint8_t* p = col + pf.col_header_size;
    for (int px = 0; px < pf.pixels_per_column; ++px)
        decode_px<P>(p + px * pf.channel_data_size, row_at(s, size_t(px) * s.w + m), 0);
}

using BlockFn = void (*)(const PacketFormat&, const uint8_t*, LidarScan&, int);

// One instance of each decoder per row of kProfiles, found by the profile at run time.
template <size_t... I>
constexpr std::array<BlockFn, sizeof...(I)> block_fns(std::index_sequence<I...>) {
    return {decode_block<kProfiles[I].profile>...};
}
template <size_t... I>
constexpr std::array<BlockFn, sizeof...(I)> column_fns(std::index_sequence<I...>) {
    return {decode_column<kProfiles[I].profile>...};
}
constexpr size_t kProfileCount = std::size(kProfiles);

size_t profile_index(LidarProfile p) {
    for (size_t i = 0; i < kProfileCount; ++i)
        if (kProfiles[i].profile == p) return i;
    return 0;
}
BlockFn block_fn(LidarProfile p) {
    static constexpr auto fns = block_fns(std::make_index_sequence<kProfileCount>{});
    return fns[profile_index(p)];
}
BlockFn column_fn(LidarProfile p) {
    static constexpr auto fns = column_fns(std::make_index_sequence<kProfileCount>{});
    return fns[profile_index(p)];
}

template <typename T>
void zero_column(std::vector<T>& v, int w, int h, int c) {
    if (v.empty()) return;
    for (int r = 0; r < h; ++r) v[size_t(r) * w + c] = 0;
}

}  // namespace

std::string size_mismatch_message(const BatcherCounters& c, const PacketFormat& pf) {
    if (c.wrong_size == 0) return {};
    std::string msg = std::to_string(c.wrong_size) + " packet" + (c.wrong_size == 1 ? "" : "s") +
                      " had " + std::to_string(c.last_wrong_size) +
                      " bytes but the metadata expects " + std::to_string(pf.lidar_packet_size) +
                      ": does udp_profile_lidar match the capture?";
    LidarProfile fits{};
    if (profile_for_packet_size(c.last_wrong_size, pf.pixels_per_column, pf.columns_per_packet,
                                fits))
        msg += std::string(" (") + std::to_string(c.last_wrong_size) + " bytes fits " +
               to_string(fits) + ")";
    return msg;
}

uint64_t reject_count(const BatcherCounters& c, PacketReject reason) {
    if (reason == PacketReject::Size) return c.wrong_size;
    if (reason == PacketReject::Crc) return c.bad_crc;
    return c.rejected[size_t(reason)];
}

uint64_t bad_packets(const BatcherCounters& c) {
    uint64_t n = 0;
    for (size_t r = 1; r < size_t(PacketReject::kCount); ++r) n += reject_count(c, PacketReject(r));
    return n;
}

void add_counters(BatcherCounters& sum, const BatcherCounters& c) {
    using B = BatcherCounters;
    // Every plain count (last_wrong_size is a size, not a count).
    static constexpr uint64_t B::*kCounts[] = {
        &B::packets,         &B::wrong_size,         &B::bad_crc,
        &B::crc_ok,          &B::bad_measurement_id, &B::invalid_columns,
        &B::lost_columns,    &B::complete_scans,     &B::incomplete_scans,
        &B::late_packets,    &B::init_id_changes,    &B::unfinished_at_end,
        &B::discarded_scans, &B::missed_frames,      &B::frame_id_resets,
        &B::wide_packets};
    static_assert(sizeof(kCounts) / sizeof(kCounts[0]) * sizeof(uint64_t) + sizeof(size_t) +
                          sizeof(B::rejected) ==
                      sizeof(B),
                  "a BatcherCounters member is missing from kCounts");
    for (auto m : kCounts) sum.*m += c.*m;
    if (c.last_wrong_size) sum.last_wrong_size = c.last_wrong_size;
    for (size_t r = 0; r < sum.rejected.size(); ++r) sum.rejected[r] += c.rejected[r];
}

ScanBatcher::ScanBatcher(const SensorInfo& info)
    : pf_(make_packet_format(info)),
      period_ns_(column_period_ns(info)),
      gate_(pf_, period_ns_, info.frames_per_second) {
    for (Slot& s : slot_)
        s.scan = LidarScan(pf_.columns_per_frame, pf_.pixels_per_column, pf_.dual);
    const int w = std::max(pf_.columns_per_frame, 0);
    int c0 = info.column_window[0], c1 = info.column_window[1];
    if (c0 < 0 || c1 < 0 || c0 >= w || c1 >= w || (c0 == 0 && c1 == 0)) c0 = 0, c1 = w - 1;
    expected_.assign(size_t(w), 0);
    // An azimuth window may wrap past column 0 (c0 > c1).
    for (int c = c0, n = 0; w > 0 && n < w; c = (c + 1) % w, ++n) {
        expected_[size_t(c)] = 1;
        if (c == c1) break;
    }
    expected_count_ = int(std::count(expected_.begin(), expected_.end(), uint8_t(1)));
    last_expected_col_ = std::max(c1, 0);
}

void ScanBatcher::start(Slot& slot, uint32_t frame_id, const LidarPacketHeader& hdr) {
    LidarScan& s = slot.scan;
    const int w = pf_.columns_per_frame, h = pf_.pixels_per_column;
    const size_t n = size_t(w) * h;
    // The scan may be the caller's previous buffer (swapped out); reshape only when needed.
    if (s.w != w || s.h != h || s.range.size() != n || s.timestamp.size() != size_t(w) ||
        (pf_.dual != !s.range2.empty()) || (pf_.dual && s.flags2.size() != n))
        s = LidarScan(w, h, pf_.dual);
    slot.state.assign(size_t(w), 0);
    slot.received = 0;
    slot.received_expected = 0;
    slot.packets_seen = 0;
    slot.active = true;
    if (started_any_) {  // frame ids that never came between this scan and the previous one
        const int gap = int16_t(uint16_t(frame_id - last_started_)) - 1;
        if (gap > 0) counters_.missed_frames += uint64_t(gap);
    }
    started_any_ = true;
    last_started_ = frame_id;
    s.frame_id = frame_id;
    s.init_id = hdr.init_id;
    s.prod_sn = hdr.prod_sn;
    s.packets = 0;
    s.valid_columns = 0;
}

void ScanBatcher::write_packet(Slot& slot, const uint8_t* packet) {
    LidarScan& s = slot.scan;
    const int w = pf_.columns_per_frame, ncols = pf_.columns_per_packet;
    const uint8_t* col0 = nth_col(pf_, 0, packet);
    const int m0 = col_measurement_id(pf_, col0);
    const LidarPacketHeader hdr = read_packet_header(pf_, packet);
    s.countdown_thermal_shutdown = hdr.countdown_thermal_shutdown;
    s.countdown_shot_limiting = hdr.countdown_shot_limiting;
    s.thermal_shutdown = hdr.thermal_shutdown;
    s.shot_limiting = hdr.shot_limiting;
    ++s.packets;
    ++slot.packets_seen;

    bool block = m0 + ncols <= w;
    for (int i = 0; i < ncols; ++i) {
        const uint8_t* col = col0 + size_t(i) * pf_.col_size;
        const int m = col_measurement_id(pf_, col);
        const uint32_t status = col_status(pf_, col);
        if (m >= w) {
            ++counters_.bad_measurement_id;
            block = false;
            continue;
        }
        if (m != m0 + i) block = false;
        uint8_t& st = slot.state[m];
        if (!(status & 1u)) {
            ++counters_.invalid_columns;
            block = false;
            if (st == 0) {
                st = 1;
                ++slot.received;
                slot.received_expected += expected_[m];
            }
            continue;
        }
        if (st != 2) {
            if (st == 0) {
                ++slot.received;
                slot.received_expected += expected_[m];
            }
            st = 2;
            ++s.valid_columns;
        }
        s.timestamp[m] = col_timestamp(pf_, col);
        s.measurement_id[m] = uint16_t(m);
        s.status[m] = status;
        s.encoder_count[m] = col_encoder(pf_, col);
    }
    if (block) {
        block_fn(pf_.profile)(pf_, col0, s, m0);
        return;
    }
    const BlockFn one = column_fn(pf_.profile);
    for (int i = 0; i < ncols; ++i) {
        const uint8_t* col = col0 + size_t(i) * pf_.col_size;
        const int m = col_measurement_id(pf_, col);
        if (m < w && (col_status(pf_, col) & 1u)) one(pf_, col, s, m);
    }
}

void ScanBatcher::emit() {
    Slot& slot = slot_[0];
    LidarScan& s = slot.scan;
    const int w = s.w, h = s.h;
    for (int c = 0; c < w; ++c) {
        if (slot.state[c] == 2) continue;
        // Zero-fill what was lost or invalid, as the SDK's batcher leaves it.
        zero_column(s.range, w, h, c);
        zero_column(s.range2, w, h, c);
        zero_column(s.signal, w, h, c);
        zero_column(s.signal2, w, h, c);
        zero_column(s.reflectivity, w, h, c);
        zero_column(s.reflectivity2, w, h, c);
        zero_column(s.near_ir, w, h, c);
        zero_column(s.flags, w, h, c);
        zero_column(s.flags2, w, h, c);
        s.timestamp[c] = 0;
        s.measurement_id[c] = 0;
        s.status[c] = 0;
        s.encoder_count[c] = 0;
    }
    const int lost = expected_count_ - slot.received_expected;
    counters_.lost_columns += uint64_t(lost);
    if (lost > 0)
        ++counters_.incomplete_scans;
    else
        ++counters_.complete_scans;
    last_emitted_frame_ = s.frame_id;
    emitted_any_ = true;
    if (out_ && !out_taken_) {  // the common case: straight to the caller
        std::swap(*out_, s);
        out_taken_ = true;
    } else {  // a second scan in one call (a believed run): handed out with the next call
        if (ready_n_ == int(ready_.size())) {
            ready_head_ = (ready_head_ + 1) % int(ready_.size());
            --ready_n_;
            ++counters_.discarded_scans;
        }
        std::swap(ready_[size_t((ready_head_ + ready_n_) % int(ready_.size()))], s);
        ++ready_n_;
    }
    slot.active = false;
    std::swap(slot_[0], slot_[1]);
}

bool ScanBatcher::take_ready(LidarScan& out) {
    if (ready_n_ == 0) return false;
    std::swap(out, ready_[size_t(ready_head_)]);
    ready_head_ = (ready_head_ + 1) % int(ready_.size());
    --ready_n_;
    return true;
}

void ScanBatcher::discard(Slot& slot) {
    if (!slot.active) return;
    ++counters_.discarded_scans;
    slot.active = false;
}

void ScanBatcher::restart() {
    discard(slot_[0]);
    discard(slot_[1]);
    emitted_any_ = false;
    started_any_ = false;
}

// FW 3.x ends packets with a CRC64, FW 2.x with filler: verify once one CRC matched; a stream
// whose first packets never match carries none, so stop computing it.
bool ScanBatcher::crc_passes(const uint8_t* packet, size_t size) {
    if (pf_.profile == LidarProfile::Legacy || crc_misses_ >= kCrcProbePackets) return true;
    if (packet_crc_ok(pf_, packet, size)) {
        ++counters_.crc_ok;
        check_crc_ = true;
        return true;
    }
    if (check_crc_) {
        ++counters_.bad_crc;
        return false;
    }
    ++crc_misses_;
    return true;
}

bool ScanBatcher::add(const uint8_t* packet, size_t size, LidarScan& out) {
    out_ = &out;
    out_taken_ = take_ready(out);  // an older scan first
    PacketSummary sum;
    const PacketReject r = check_lidar_packet(pf_, period_ns_, packet, size, sum);
    if (r == PacketReject::Size) {
        ++counters_.wrong_size;
        counters_.last_wrong_size = size;
    } else if (r != PacketReject::None) {
        ++counters_.rejected[size_t(r)];
    } else if (crc_passes(packet, size)) {
        switch (gate_.offer(packet, sum)) {
            case StreamGate::Verdict::Follows:
                accept(packet, sum);
                break;
            case StreamGate::Verdict::Held:
                ++counters_.rejected[size_t(PacketReject::Stream)];
                break;
            case StreamGate::Verdict::Duplicate:
                ++counters_.late_packets;
                break;
            case StreamGate::Verdict::Confirmed:
                believe_run(StreamGate::kConfirmPackets - 1);
                break;
        }
    }
    out_ = nullptr;
    return out_taken_;
}

// A run of agreeing packets that did not follow the stream: the first packets of a stream, a
// sensor restart (init_id changed, or LEGACY frame ids far behind), or a jump ahead in time.
void ScanBatcher::believe_run(int already_counted) {
    counters_.rejected[size_t(PacketReject::Stream)] -= uint64_t(already_counted);
    const PacketSummary& first = gate_.confirmed_summary(0);
    if (gate_.anchored()) {
        if (first.init_id != gate_.init_id()) {
            ++counters_.init_id_changes;  // frame ids start over: nothing open can finish
            restart();
        } else if (int16_t(uint16_t(first.frame_id - gate_.frame())) < -kRestartFrames) {
            // Else every later frame would be dropped as late until the ids caught up.
            ++counters_.frame_id_resets;
            restart();
        }
    }
    gate_.forget();  // the stream continues from this run
    for (int i = 0; i < gate_.confirmed_size(); ++i)
        accept(gate_.confirmed_packet(i), gate_.confirmed_summary(i));
}

void ScanBatcher::accept(const uint8_t* packet, const PacketSummary& sum) {
    gate_.anchor(sum);
    // Counted before the late check: a wider mode's second half comes after its scan is done.
    if (sum.first_id >= pf_.columns_per_frame) ++counters_.wide_packets;
    const LidarPacketHeader hdr = read_packet_header(pf_, packet);
    const uint32_t frame = sum.frame_id;
    if (!slot_[0].active) {
        if (emitted_any_ && int16_t(uint16_t(frame - last_emitted_frame_)) <= 0) {
            ++counters_.late_packets;
            return;
        }
        start(slot_[0], frame, hdr);
    }
    int d = int16_t(uint16_t(frame - slot_[0].scan.frame_id));
    if (d < 0) {
        ++counters_.late_packets;
        return;
    }
    bool emitted = false;
    if (d >= 2) {
        // A packet two frames ahead: the open scan can get nothing more.
        emit();
        emitted = true;
        if (slot_[0].active && int16_t(uint16_t(frame - slot_[0].scan.frame_id)) >= 2)
            discard(slot_[0]);
        if (!slot_[0].active) start(slot_[0], frame, hdr);
        d = int16_t(uint16_t(frame - slot_[0].scan.frame_id));
    }
    ++counters_.packets;
    if (d == 0) {
        write_packet(slot_[0], packet);
        if (!emitted && slot_[0].received_expected == expected_count_) emit();
        return;
    }
    // d == 1: the following frame.
    if (!slot_[1].active) start(slot_[1], frame, hdr);
    write_packet(slot_[1], packet);
    if (!emitted && slot_[1].packets_seen >= kReorderPackets) emit();
}

bool ScanBatcher::flush(LidarScan& out) {
    if (take_ready(out)) return true;
    out_ = &out;
    out_taken_ = false;
    // A stream too short to confirm (a one-packet capture): believe its longest run.
    if (!gate_.anchored() && gate_.confirm_best()) believe_run(gate_.confirmed_size());
    Slot& s = slot_[0];
    if (out_taken_ || !s.active) {
        out_ = nullptr;
        return out_taken_;
    }
    const bool last = !slot_[1].active;
    if (last && s.state[size_t(last_expected_col_)] == 0 && emitted_any_) {
        // The capture stopped inside this scan: not a loss, and not a scan worth emitting (a
        // capture shorter than one scan still gives its one partial scan, as the SDK does).
        ++counters_.unfinished_at_end;
        s.active = false;
        out_ = nullptr;
        return false;
    }
    emit();
    out_ = nullptr;
    return out_taken_;
}

}  // namespace persontrack::ouster
