// Fault-test harness: a simulated scenario's lidar packets, a fault applied to that packet
// stream, and the decoder (ScanBatcher) + Pipeline + scorer run over it, all in memory.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "persontrack/eval/frames.h"
#include "persontrack/eval/metrics.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/sim/scenario.h"

namespace pt_rel {

using namespace persontrack;

// One lidar UDP payload and the simulated frame (0-based index) it belongs to.
struct Packet {
    std::vector<uint8_t> bytes;
    int frame = 0;
    uint64_t time_ns = 0;  // capture time
};

// A scenario simulated once: packets in capture order, truth per frame index.
struct Recording {
    ouster::SensorInfo info;
    std::vector<Packet> packets;
    std::vector<eval::TruthFrame> truth;  // index = frame
    int frames = 0;
    int packets_per_frame = 0;
    double fps = 10;
};

// Frames [0, frames) of tools/scenarios/<name>.yaml; `edit` may change the scenario first
// (profile, init_id, frame_id_start). Only frames in `only` when it is non-empty.
Recording record(const std::string& name, int frames,
                 const std::function<void(sim::Scenario&)>& edit = {},
                 const std::set<int>& only = {});

// baseline.yaml, frames [0, kBaselineFrames), LEGACY 1024x10: simulated once per process.
constexpr int kBaselineFrames = 200;  // 20 s at 10 Hz
const Recording& baseline();

// The result of feeding a packet stream through the batcher and the pipeline.
struct Run {
    std::vector<eval::TrackFrame> tracks;  // one per processed scan, frame_id = truth frame_id
    std::vector<int> processed;            // frame index of each processed scan
    ouster::BatcherCounters counters;
    int pipeline_resets = 0;  // sensor restarts seen by the batcher -> Pipeline::reset()
    int unknown_frames = 0;   // scans whose (restart epoch, frame_id) matched no simulated frame
};

// Feeds a foreign datagram into the same batcher (hostile input between real packets).
using Feed = std::function<void(const uint8_t* data, size_t size)>;

// Feeds `packets` (usually a faulted copy of rec.packets) through ScanBatcher + Pipeline,
// as the daemon does: a sensor restart resets the pipeline. before_packet(i, feed) may feed
// foreign datagrams before packet i.
Run run(const Recording& rec, const std::vector<Packet>& packets,
        const std::function<void(size_t, const Feed&)>& before_packet = {});

// The clean run of baseline(), computed once per process.
const Run& clean_baseline();

// Scores the run on the frames in `keep` only (truth and tracks both restricted to them).
eval::Metrics score_on(const Recording& rec, const Run& r, const std::set<int>& keep);

// Frames [0, rec.frames) minus the touched ones and `recovery` frames after each touched run.
std::set<int> clean_parts(const Recording& rec, const std::set<int>& touched, int recovery);
// Frame indices any of whose packets differ between the clean and the faulted stream.
std::set<int> touched_frames(const std::vector<Packet>& clean, const std::vector<Packet>& faulted);

// Checks |fault - clean| <= 2 points on accuracy, precision, recall, F1 and MOTA (Catch2).
void require_within_two_points(const eval::Metrics& clean, const eval::Metrics& fault);

}  // namespace pt_rel
