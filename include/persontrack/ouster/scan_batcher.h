// Assembles lidar packets into full scans by frame_id, zero-filling what was lost.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/packet_check.h"
#include "persontrack/ouster/packet_format.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/ouster/stream_gate.h"

namespace persontrack::ouster {

struct BatcherCounters {
    uint64_t packets = 0;             // accepted lidar packets
    uint64_t wrong_size = 0;          // dropped: size fits no packet of this metadata
    uint64_t bad_crc = 0;             // dropped: CRC64 mismatch
    uint64_t crc_ok = 0;              // packets whose CRC64 footer verified
    uint64_t bad_measurement_id = 0;  // columns dropped: measurement id >= columns_per_frame
    uint64_t invalid_columns = 0;     // columns with status bit 0 clear
    uint64_t lost_columns = 0;        // columns never received in emitted scans
    uint64_t complete_scans = 0;
    uint64_t incomplete_scans = 0;
    uint64_t late_packets = 0;       // dropped: belonged to an already emitted scan
    uint64_t init_id_changes = 0;    // sensor restarts seen
    uint64_t unfinished_at_end = 0;  // flush(): the capture ended inside a later scan; not emitted
    uint64_t discarded_scans = 0;    // partial scans dropped (init_id change, stale by 2+ frames)
    size_t last_wrong_size = 0;      // size of the last wrong-size packet, for the error message
    uint64_t missed_frames = 0;      // frame ids jumped over between scans (silence, burst loss)
    uint64_t frame_id_resets = 0;    // restarts seen as a frame id far behind (LEGACY: no init_id)
    uint64_t wide_packets = 0;       // valid packets whose first column lies past the width
    // Packets dropped by packet_check.h's reasons other than Size and Crc (those are wrong_size
    // and bad_crc above); Stream counts packets held that never joined a believed run.
    std::array<uint64_t, size_t(PacketReject::kCount)> rejected{};
};

// Packets dropped for a reason (Size and Crc included); their sum is "packets_bad".
uint64_t reject_count(const BatcherCounters& counters, PacketReject reason);
uint64_t bad_packets(const BatcherCounters& counters);
// Adds every count of c to sum (last_wrong_size: c's when it saw one).
void add_counters(BatcherCounters& sum, const BatcherCounters& c);

// One plain line when packets did not fit the metadata, e.g. "1200 packets had 8448 bytes but the
// metadata expects 6464: does udp_profile_lidar match the capture?"; empty when all fit.
std::string size_mismatch_message(const BatcherCounters& counters, const PacketFormat& pf);

class ScanBatcher {
public:
    explicit ScanBatcher(const SensorInfo& info);

    // Feeds one lidar UDP payload. Returns true when a scan finished; it is then moved into out
    // (swapped: pass the same out every time and no memory is allocated in steady state). A
    // packet that fails packet_check.h or does not follow the stream (stream_gate.h) is counted
    // and changes nothing; should one packet finish two scans, the second comes with the next.
    bool add(const uint8_t* packet, size_t size, LidarScan& out);
    // Emits the scans still being assembled (end of a capture), oldest first; call until false.
    // A last scan the capture ended inside (its final column never came) is dropped and counted.
    bool flush(LidarScan& out);

    const BatcherCounters& counters() const { return counters_; }
    const PacketFormat& format() const { return pf_; }

    // Packets of the next frame to wait for before emitting an unfinished scan (reordering).
    static constexpr int kReorderPackets = 2;
    // Packets without a matching CRC64 before concluding the firmware sends none (FW < 3).
    static constexpr int kCrcProbePackets = 16;
    // A frame id this many frames behind the open/last scan is a sensor restart, not lateness.
    static constexpr int kRestartFrames = StreamGate::kLateFrames;

private:
    // A scan being assembled: per column 0 = never seen, 1 = seen invalid, 2 = data written.
    struct Slot {
        LidarScan scan;
        std::vector<uint8_t> state;
        int received = 0;           // distinct columns seen
        int received_expected = 0;  // of those, inside the metadata's column_window
        int packets_seen = 0;
        bool active = false;
    };
    void start(Slot& slot, uint32_t frame_id, const LidarPacketHeader& hdr);
    void write_packet(Slot& slot, const uint8_t* packet);
    void emit();  // slot_[0] -> *out_ (else the ready scans), slot_[1] becomes slot_[0]
    bool take_ready(LidarScan& out);
    void discard(Slot& slot);
    void restart();
    bool crc_passes(const uint8_t* packet, size_t size);
    void accept(const uint8_t* packet, const PacketSummary& sum);
    void believe_run(int already_counted);

    PacketFormat pf_;
    double period_ns_ = 0;
    BatcherCounters counters_;
    StreamGate gate_;
    Slot slot_[2];                    // [0] the oldest open scan, [1] the following frame
    LidarScan* out_ = nullptr;        // the caller's scan during add()/flush()
    bool out_taken_ = false;          // it holds a scan already
    std::array<LidarScan, 3> ready_;  // emitted scans not yet handed out, oldest at ready_head_
    int ready_head_ = 0, ready_n_ = 0;
    bool emitted_any_ = false;
    uint16_t last_emitted_frame_ = 0;
    bool check_crc_ = false;
    int crc_misses_ = 0;
    bool started_any_ = false;   // a scan was started since the last restart
    uint16_t last_started_ = 0;  // frame id of the last scan started, to count missed frames
    // Columns the sensor measures (column_window; it may wrap); the others are not "lost".
    std::vector<uint8_t> expected_;
    int expected_count_ = 0;
    int last_expected_col_ = 0;
};

}  // namespace persontrack::ouster
