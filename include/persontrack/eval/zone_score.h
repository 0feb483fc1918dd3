// Zone counting against simulator truth (persontrack eval --zones): the same zone engine run on
// the truth persons and on the tracks, events compared per zone and direction.
//
// - True events: the truth persons of every truth frame (all listed persons, hidden ones too:
//   they are physically there) through the zone engine; counted events: the tracks (confirmed
//   seen, coasting held) of every TRACKS frame, after exclude zones. Only crossings count.
// - Counting accuracy per zone and direction: 1 - |counted - true| / true (1 when both are 0);
//   overall: 1 - sum |counted - true| / sum true.
// - Matched: a counted event within match_s (1 s) of a true one of the same zone and
//   direction, one to one, in time order; timely = matched / true.
// - Occupancy error: per count zone and TRACKS frame with a truth frame, |counted - true|.
#pragma once

#include <string>
#include <vector>

#include "persontrack/eval/frames.h"
#include "persontrack/zones/engine.h"
#include "persontrack/zones/site.h"
#include "persontrack/zones/zones.h"

namespace persontrack::eval {

struct ZoneScoreParams {
    double match_s = 1.0;
    zones::SitePose pose;         // sensor -> site (truth is in the sensor frame)
    bool tracks_in_site = false;  // the tracks came from a daemon with site.* set
};

struct DirectionScore {
    std::string zone, event;  // enter/exit or in/out
    int64_t truth = 0, counted = 0, matched = 0;
    double accuracy() const;
    double timely() const;
};

struct OccupancyScore {
    std::string zone;
    int64_t frames = 0, frames_off = 0;
    double abs_error_sum = 0;
};

struct ZoneMetrics {
    std::vector<DirectionScore> directions;
    std::vector<OccupancyScore> occupancy;
    std::vector<zones::ZoneEvent> truth_events, track_events;  // the counted ones, in order
    double accuracy() const;                                   // over every zone and direction
    double timely() const;
};

ZoneMetrics score_zones(const zones::ZoneSet& set, const std::vector<TruthFrame>& truth,
                        const std::vector<TrackFrame>& tracks, const ZoneScoreParams& p);
std::string zone_metrics_text(const ZoneMetrics& m);
std::string zone_metrics_json(const ZoneMetrics& m);  // one JSON object
// eval --zone-events: one JSON line per counted event, "source" truth or tracks, by time.
std::string zone_events_jsonl(const zones::ZoneSet& set, const ZoneMetrics& m);

}  // namespace persontrack::eval
