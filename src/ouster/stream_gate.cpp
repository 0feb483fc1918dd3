// Stream following by frame id and time: frame k starts k frame periods after frame 0.
#include "persontrack/ouster/stream_gate.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace persontrack::ouster {

namespace {

constexpr double kFrameTolerance = 0.25;  // of a frame period, plus 1 % of the time apart

int frame_delta(uint16_t to, uint16_t from) { return int16_t(uint16_t(to - from)); }

}  // namespace

StreamGate::StreamGate(const PacketFormat& pf, double column_period_ns, int frames_per_second)
    : pf_(pf),
      period_ns_(column_period_ns),
      frame_ns_(frames_per_second > 0 ? 1e9 / frames_per_second : 0) {
    for (Run& r : runs_)  // allocated once: a flood never grows the heap
        for (auto& buf : r.packets) buf.reserve(pf_.lidar_packet_size);
}

double StreamGate::frame_start(const PacketSummary& s) const {
    if (s.timestamp0 == 0 || frame_ns_ <= 0) return 0;
    const double period = s.other_mode ? s.column_period_ns : period_ns_;
    return double(s.timestamp0) - s.first_id * period;
}

// Its time agrees with its frame id, counted from a frame whose start is known.
bool StreamGate::on_time(const PacketSummary& s, uint16_t frame, double start) const {
    const int d = frame_delta(s.frame_id, frame);
    const double t = frame_start(s);
    if (t == 0 || start == 0) return d >= -1 && d <= 1;  // no clock: only neighbouring frames
    const double expected = start + d * frame_ns_;
    return std::abs(t - expected) <= kFrameTolerance * frame_ns_ + 0.01 * std::abs(d * frame_ns_);
}

bool StreamGate::extends(const Run& r, const PacketSummary& s) const {
    const PacketSummary& last = r.sums[size_t(r.n - 1)];
    if (s.init_id != last.init_id) return false;
    const int d = frame_delta(s.frame_id, last.frame_id);
    if (d < 0 || d > 1 || (d == 0 && s.first_id <= last.first_id)) return false;  // forward only
    return on_time(s, last.frame_id, frame_start(last));
}

void StreamGate::put(Run& r, const uint8_t* packet, const PacketSummary& s) {
    auto& buf = r.packets[size_t(r.n)];
    buf.assign(packet, packet + pf_.lidar_packet_size);
    r.sums[size_t(r.n)] = s;
    ++r.n;
    r.touched = ++tick_;
}

void StreamGate::release() {
    if (confirmed_) confirmed_->n = 0;
    confirmed_ = nullptr;
}

StreamGate::Verdict StreamGate::offer(const uint8_t* packet, const PacketSummary& s) {
    release();
    if (anchored_ && s.init_id == init_id_ && frame_delta(s.frame_id, ref_frame_) >= -kLateFrames &&
        on_time(s, ref_frame_, ref_start_))
        return Verdict::Follows;
    Run* run = nullptr;
    for (Run& r : runs_) {
        if (r.n == 0 || r.n >= kConfirmPackets) continue;
        const PacketSummary& last = r.sums[size_t(r.n - 1)];
        if (last.frame_id == s.frame_id && last.first_id == s.first_id &&
            last.init_id == s.init_id &&
            std::memcmp(r.packets[size_t(r.n - 1)].data(), packet, pf_.lidar_packet_size) == 0)
            return Verdict::Duplicate;
        if (extends(r, s)) run = &r;
    }
    // A new run in the shortest run's slot, the least recently touched of those: forged packets
    // agree with nothing, so a burst of them replaces one another, not a real stream's run.
    if (run == nullptr) {
        run = &*std::min_element(runs_.begin(), runs_.end(), [](const Run& a, const Run& b) {
            return a.n != b.n ? a.n < b.n : a.touched < b.touched;
        });
        run->n = 0;
    }
    put(*run, packet, s);
    if (run->n < kConfirmPackets) return Verdict::Held;
    confirmed_ = run;
    for (Run& r : runs_)  // the others were junk or a stream given up
        if (&r != run) r.n = 0;
    run->touched = 0;  // reused first once released
    return Verdict::Confirmed;
}

bool StreamGate::confirm_best() {
    release();
    Run* best = nullptr;
    for (Run& r : runs_)
        if (r.n > 0 && (!best || r.n > best->n || (r.n == best->n && r.touched > best->touched)))
            best = &r;
    if (!best) return false;
    for (Run& r : runs_)
        if (&r != best) r.n = 0;
    confirmed_ = best;
    return true;
}

void StreamGate::anchor(const PacketSummary& s) {
    if (anchored_ && s.init_id == init_id_ && frame_delta(s.frame_id, ref_frame_) < 0) return;
    anchored_ = true;
    init_id_ = s.init_id;
    ref_frame_ = s.frame_id;
    ref_start_ = frame_start(s);
}

int StreamGate::held() const {
    int n = 0;
    for (const Run& r : runs_) n += r.n;
    return n;
}

}  // namespace persontrack::ouster
