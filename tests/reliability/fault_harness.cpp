// Implementation of the fault-test harness (see fault_harness.h).
#include "fault_harness.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <utility>

#include "persontrack/ouster/packet_format.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/sim/simulator.h"
#include "persontrack/sim/truth.h"
#include "support/paths.h"

namespace pt_rel {

namespace {

// Restarts the batcher has seen; each starts a new frame_id epoch.
uint64_t restarts(const ouster::BatcherCounters& c) {
    return c.init_id_changes + c.frame_id_resets;
}

uint16_t packet_frame_id(const ouster::PacketFormat& pf, const uint8_t* p) {
    return pf.profile == ouster::LidarProfile::Legacy
               ? ouster::col_frame_id(pf, ouster::nth_col(pf, 0, p))
               : ouster::read_packet_header(pf, p).frame_id;
}

}  // namespace

Recording record(const std::string& name, int frames,
                 const std::function<void(sim::Scenario&)>& edit, const std::set<int>& only) {
    const std::string yaml =
        (pt_test::source_dir() / "tools" / "scenarios" / (name + ".yaml")).string();
    sim::Scenario sc = sim::load_scenario(yaml);
    if (edit) edit(sc);
    sim::Simulator simulator(std::move(sc), 1);
    Recording rec;
    rec.info = simulator.info();
    rec.frames = frames;
    rec.fps = 1.0 / simulator.frame_period_s();
    rec.truth.resize(size_t(frames));
    sim::SimFrame f;
    for (int i = 0; i < frames; ++i) {
        if (!only.empty() && !only.count(i)) continue;
        simulator.frame(i, f);
        rec.truth[size_t(i)] = eval::parse_truth(sim::truth_line(f.truth), name).at(0);
        int n = 0;
        for (io::UdpDatagram& d : simulator.datagrams(f)) {
            if (d.dst_port != rec.info.udp_port_lidar) continue;  // IMU packets: not batched
            rec.packets.push_back({std::move(d.payload), i, d.timestamp_ns});
            ++n;
        }
        rec.packets_per_frame = std::max(rec.packets_per_frame, n);
    }
    return rec;
}

Run run(const Recording& rec, const std::vector<Packet>& packets,
        const std::function<void(size_t, const Feed&)>& before_packet) {
    perception::PipelineParams params = perception::preset_params("default");
    params.frame_period_s = float(1.0 / rec.fps);
    perception::Pipeline pipeline(params);
    ouster::ScanBatcher batcher(rec.info);
    const ouster::PacketFormat& pf = batcher.format();
    const perception::PointLut lut = perception::make_point_lut(rec.info);
    perception::ScanPoints points;
    ouster::LidarScan scan;
    std::map<std::pair<uint64_t, uint16_t>, int> frame_of;  // (epoch, frame_id) -> frame index
    uint64_t epoch = 0;
    Run r;

    auto process = [&](const ouster::LidarScan& s) {
        const auto it = frame_of.find({epoch, s.frame_id});
        if (it == frame_of.end()) {
            ++r.unknown_frames;
            return;
        }
        perception::make_scan_points(s, lut, points);
        const perception::FrameResult res = pipeline.process(points);
        eval::TrackFrame tf;
        tf.frame_id = rec.truth[size_t(it->second)].frame_id;
        tf.sensor_time_ns = rec.truth[size_t(it->second)].sensor_time_ns;
        for (const perception::TrackOutput& t : res.tracks)
            tf.tracks.push_back({int64_t(t.id), perception::to_string(t.state), t.x, t.y, t.z});
        r.tracks.push_back(std::move(tf));
        r.processed.push_back(it->second);
    };
    auto add = [&](const uint8_t* data, size_t size, int frame) {
        const bool emitted = batcher.add(data, size, scan);
        if (restarts(batcher.counters()) != epoch) {
            epoch = restarts(batcher.counters());
            pipeline.reset();  // what persontrackd does on a sensor restart
            ++r.pipeline_resets;
        }
        if (frame >= 0 && size == pf.lidar_packet_size)
            frame_of[{epoch, packet_frame_id(pf, data)}] = frame;
        if (emitted) process(scan);
    };
    const Feed foreign = [&](const uint8_t* data, size_t size) { add(data, size, -1); };
    for (size_t i = 0; i < packets.size(); ++i) {
        if (before_packet) before_packet(i, foreign);
        add(packets[i].bytes.data(), packets[i].bytes.size(), packets[i].frame);
    }
    while (batcher.flush(scan)) process(scan);
    r.counters = batcher.counters();
    return r;
}

const Recording& baseline() {
    static const Recording rec = record("baseline", kBaselineFrames);
    return rec;
}

const Run& clean_baseline() {
    static const Run r = run(baseline(), baseline().packets);
    return r;
}

eval::Metrics score_on(const Recording& rec, const Run& r, const std::set<int>& keep) {
    std::vector<eval::TruthFrame> truth;
    for (int i : keep) truth.push_back(rec.truth[size_t(i)]);
    std::vector<eval::TrackFrame> tracks;
    for (size_t k = 0; k < r.tracks.size(); ++k)
        if (keep.count(r.processed[k])) tracks.push_back(r.tracks[k]);
    return eval::score(truth, tracks);
}

std::set<int> touched_frames(const std::vector<Packet>& clean, const std::vector<Packet>& faulted) {
    // A frame is untouched when its packets arrive unchanged, complete and in order.
    std::map<int, std::vector<const std::vector<uint8_t>*>> a, b;
    for (const Packet& p : clean) a[p.frame].push_back(&p.bytes);
    for (const Packet& p : faulted)
        if (p.frame >= 0) b[p.frame].push_back(&p.bytes);
    std::set<int> touched;
    for (const auto& [frame, list] : a) {
        const auto it = b.find(frame);
        bool same = it != b.end() && it->second.size() == list.size();
        for (size_t k = 0; same && k < list.size(); ++k) same = *list[k] == *it->second[k];
        if (!same) touched.insert(frame);
    }
    // Packets moved across a frame boundary touch the frames on both sides.
    for (size_t k = 1; k < faulted.size(); ++k)
        if (faulted[k].frame >= 0 && faulted[k - 1].frame > faulted[k].frame)
            touched.insert({faulted[k].frame, faulted[k - 1].frame});
    return touched;
}

std::set<int> clean_parts(const Recording& rec, const std::set<int>& touched, int recovery) {
    std::set<int> keep;
    int last_touched = -1000000;
    for (int i = 0; i < rec.frames; ++i) {
        if (touched.count(i)) {
            last_touched = i;
            continue;
        }
        if (i - last_touched > recovery) keep.insert(i);
    }
    return keep;
}

void require_within_two_points(const eval::Metrics& clean, const eval::Metrics& fault) {
    INFO("clean run:\n"
         << eval::metrics_text(clean) << "\nfaulted run:\n"
         << eval::metrics_text(fault));
    REQUIRE(clean.gt_visible > 0);  // the clean parts hold persons to track
    CHECK(fault.processed_frames == clean.processed_frames);
    CHECK(std::fabs(fault.accuracy() - clean.accuracy()) <= 0.02);
    CHECK(std::fabs(fault.precision() - clean.precision()) <= 0.02);
    CHECK(std::fabs(fault.recall() - clean.recall()) <= 0.02);
    CHECK(std::fabs(fault.f1() - clean.f1()) <= 0.02);
    CHECK(std::fabs(fault.mota() - clean.mota()) <= 0.02);
}

}  // namespace pt_rel
