// Does a self-consistent lidar packet follow the stream (same init_id, a frame id that its
// timestamps agree with)? Packets that do not are held in runs; a run is believed (a sensor
// restart, a jump, or the first packets of a stream) only once kConfirmPackets of its packets
// agree with each other, so no single forged packet can move the batcher.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "persontrack/ouster/packet_check.h"
#include "persontrack/ouster/packet_format.h"

namespace persontrack::ouster {

class StreamGate {
public:
    static constexpr int kConfirmPackets = 4;  // agreeing packets that make a run believed
    static constexpr int kRuns = 8;            // runs held at once: a restart amid junk
    // Frames behind the stream a packet may be and still follow it (late); further back is a
    // restart even when its time fits (a rebooted sensor's clock and ids start over alike).
    static constexpr int kLateFrames = 10;

    StreamGate(const PacketFormat& pf, double column_period_ns, int frames_per_second);

    // Duplicate: a copy of a packet already held (counted late, as a copy in the stream is).
    enum class Verdict { Follows, Held, Duplicate, Confirmed };
    Verdict offer(const uint8_t* packet, const PacketSummary& s);
    // At the end of a stream that was never anchored: believe the longest held run.
    bool confirm_best();

    // The run just confirmed, oldest first (valid until the next offer()).
    int confirmed_size() const { return confirmed_ ? confirmed_->n : 0; }
    const uint8_t* confirmed_packet(int i) const { return confirmed_->packets[size_t(i)].data(); }
    const PacketSummary& confirmed_summary(int i) const { return confirmed_->sums[size_t(i)]; }

    // The stream continues from this accepted packet (a late one does not move it back).
    void anchor(const PacketSummary& s);
    bool anchored() const { return anchored_; }
    uint16_t frame() const { return ref_frame_; }
    uint32_t init_id() const { return init_id_; }
    void forget() { anchored_ = false; }  // a restart: the next run anchors anew
    int held() const;                     // packets held in runs now

private:
    struct Run {
        std::array<std::vector<uint8_t>, kConfirmPackets> packets;
        std::array<PacketSummary, kConfirmPackets> sums;
        int n = 0;
        uint64_t touched = 0;
    };
    double frame_start(const PacketSummary& s) const;  // ns; 0 when the packet has no time
    bool on_time(const PacketSummary& s, uint16_t frame, double start) const;
    bool extends(const Run& r, const PacketSummary& s) const;
    void put(Run& r, const uint8_t* packet, const PacketSummary& s);

    PacketFormat pf_;
    double period_ns_ = 0, frame_ns_ = 0;
    bool anchored_ = false;
    uint16_t ref_frame_ = 0;
    uint32_t init_id_ = 0;
    double ref_start_ = 0;  // frame start time of ref_frame_ (0: unknown)
    std::array<Run, kRuns> runs_;
    uint64_t tick_ = 0;
    Run* confirmed_ = nullptr;
    void release();  // the confirmed run's slot is free again
};

}  // namespace persontrack::ouster
