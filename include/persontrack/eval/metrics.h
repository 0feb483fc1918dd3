// Scores a TRACKS stream against simulator truth: the thesis's section 5.1 metrics + CLEAR-MOT.
//
// Definitions (per frame matched by frame_id; only frames the pipeline processed are scored):
// - A truth person is VISIBLE in a frame when its `visible` flag is set and it has at least
//   min_points returns; otherwise it is HIDDEN (listed, in the scene, but occluded or too sparse).
// - Scored tracks are those in state "confirmed" (and "coasting", unseen this scan, when
//   count_coasting).
// - Matching: one Hungarian assignment per frame of tracks to persons within gate_m in the
//   ground plane (x,y). It maximises, in this order: the number of matches, matches to visible
//   (rather than hidden) persons, pairs continuing the previous frame's pairing, then it
//   minimises the summed distance.
// - TP: track matched to a visible person. FN: visible person unmatched. FP: track matched to
//   no person. A track matched to a hidden person is neither (it is not wrong to keep tracking
//   an occluded person).
// - accuracy = TP/GT (visible person-frames), as eq. 5.1, docs/design.md and issue 5 define it.
// - table_accuracy = TP/(TP+FP+FN): what the thesis's Table 5.1 actually computed: every row
//   satisfies 1/A = 1/P + 1/R - 1 (e.g. 81.42 from P 92.21, R 87.44); reported for comparison.
// - precision = TP/(TP+FP), recall = TP/(TP+FN), F1 = 2PR/(P+R).
// - MOTA = 1 - (FN + FP + IDSW)/GT_visible; MOTP = mean ground-plane distance of TP matches (m).
// - ID switch: a person matched to a different track id than at its previous match.
// - Track loss: a person that was matched while visible in the previous scored frame, is still
//   visible, and is matched to no track now (its track ended or drifted beyond the gate).
// - Mover false tracks: unmatched tracks within gate_m of a truth mover (e.g. the cart).
// - frequency = processed frames / truth frames (eq. 5.5; times fps for the thesis's Hz).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "persontrack/eval/breakdown.h"
#include "persontrack/eval/frames.h"

namespace persontrack::eval {

struct ScoreParams {
    double gate_m = 0.5;
    int min_points = 20;
    bool count_coasting = false;
    bool record_events = false;  // fill Metrics::events (for `eval --events`)
    bool breakdown = false;      // fill Metrics::breakdown (for `eval --breakdown`)
};

struct PersonScore {
    int id = 0;
    int64_t present = 0;  // scored frames where it is listed
    int64_t visible = 0;  // ... and visible
    int64_t matched = 0;  // visible frames with a matching track (TP)
    int64_t id_switches = 0;
    int64_t losses = 0;
    int64_t first_visible_frame = -1;  // index into the scored frames, -1 if never
    int64_t first_match_frame = -1;
    double recall() const { return visible ? double(matched) / visible : 1.0; }
};

// One scoring error, to find where a run goes wrong.
struct ScoreEvent {
    uint32_t frame_id = 0;
    std::string kind;     // "FP", "FN", "IDSW", "LOSS"
    int person = 0;       // truth person id (0 for FP)
    int64_t track = 0;    // track id (0 for FN/LOSS)
    double x = 0, y = 0;  // where: the track (FP) or the person
};

struct Metrics {
    int64_t truth_frames = 0;
    int64_t processed_frames = 0;  // TRACKS lines whose frame_id is in the truth
    int64_t extra_frames = 0;      // TRACKS lines with no truth frame (ignored)
    int64_t duplicate_frames = 0;  // repeated frame_ids in the tracks (ignored)
    int64_t gt_present = 0;        // person-frames listed
    int64_t gt_visible = 0;        // person-frames visible
    int64_t tp = 0, fp = 0, fn = 0;
    int64_t hidden_matches = 0;
    int64_t id_switches = 0;
    int64_t track_losses = 0;
    int64_t mover_false_frames = 0;  // track-frames on a mover
    int64_t mover_false_tracks = 0;  // distinct track ids that sat on a mover
    int64_t track_ids = 0;           // distinct scored track ids
    int64_t false_track_ids = 0;     // distinct scored track ids never matched to a person
    // FP track-frames within gate_m of a person another track matches (a person tracked twice,
    // e.g. by two sensors not fused), and their distinct track ids.
    int64_t duplicates = 0, duplicate_track_ids = 0;
    int64_t scored_track_frames = 0;  // scored tracks summed over frames
    double distance_sum = 0;          // of TP matches, metres
    double latency_median_ms = 0, latency_max_ms = 0;
    double fps = 0;  // from truth sensor times (0 when unknown)
    std::vector<PersonScore> persons;
    std::vector<ScoreEvent> events;  // only with ScoreParams::record_events
    bool has_breakdown = false;      // ScoreParams::breakdown
    Breakdown breakdown;

    double accuracy() const;
    double table_accuracy() const;
    double precision() const;
    double recall() const;
    double f1() const;
    double mota() const;
    double person_minutes() const;  // visible person-frames / fps / 60 (0 without fps)
    double motp() const;
    double frequency() const;
};

Metrics score(const std::vector<TruthFrame>& truth, const std::vector<TrackFrame>& tracks,
              const ScoreParams& params = {});

// One JSON object (pretty with indent >= 0) and a short human-readable report.
std::string metrics_json(const Metrics& m, int indent = -1);
std::string metrics_text(const Metrics& m);
// One JSON line per event.
std::string events_jsonl(const Metrics& m);

}  // namespace persontrack::eval
