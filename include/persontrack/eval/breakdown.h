// Precision and recall broken down by what a person is like in that frame (issue 14): range from
// the sensor, returns on it, stature, speed. Filled by score() with ScoreParams::breakdown.
//
// Per visible person-frame: TP when a track matched it, FN when none did, counted in the bin of
// its range (ground-plane distance in the sensor frame), points, stature (the tallest truth
// height of that id over the run) and speed (truth displacement over about 1 s). A false
// track (FP) has no person, so it counts only in the range axis, by the track's own range;
// precision is reported for that axis only.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "persontrack/eval/frames.h"

namespace persontrack::eval {

struct BinCount {
    int64_t tp = 0, fn = 0, fp = 0;
};

struct Axis {
    std::string name;           // "range_m", "points", "height_m", "speed_mps"
    std::vector<double> lower;  // lower edge of each bin; a value below lower[0] is in no bin
    bool counts_fp = false;
    std::vector<BinCount> bins;
    int bin(double v) const;            // -1 below the first edge
    std::string label(size_t i) const;  // "3-6", "200+"
};

struct Breakdown {
    Axis range, points, height, speed;
    std::vector<Axis*> axes() { return {&range, &points, &height, &speed}; }
    std::vector<const Axis*> axes() const { return {&range, &points, &height, &speed}; }
};

Breakdown make_breakdown();  // the bins of issue 14, empty counts

// What the breakdown needs beyond one frame: each person-frame's speed and each id's stature.
struct PersonFacts {
    std::unordered_map<const TruthFrame*, std::vector<double>> speed;  // aligned with persons
    std::map<int, double> stature;
};
PersonFacts person_facts(const std::vector<TruthFrame>& truth);

// Adds one person-frame (matched or not) or one false track to the bins.
void count_person(Breakdown& b, const TruthObject& p, double speed, double stature, bool matched);
void count_false_track(Breakdown& b, double x, double y);

}  // namespace persontrack::eval
