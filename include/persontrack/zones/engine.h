// Tracks -> zone events and counters (docs/zones.md): plain state updated by free functions, the
// same for the daemon's tracks and for the simulator's truth (persontrack eval --zones).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "persontrack/zones/zones.h"

namespace persontrack::zones {

// One track (or truth person) in the site frame at one instant.
struct TrackPoint {
    int64_t id = 0;
    double x = 0, y = 0, z = 0;
    bool seen = true;  // false: coasting (predicted, not seen): it holds its zones, moves none
    // Not confirmed yet: it takes sides and crosses like any track, but its events wait for
    // the confirmation (then released with their own time) and die with it if it never is.
    bool tentative = false;
};

// enter/exit (count zones), in/out (lines). "how": crossed (the edge or line), born (first seen
// inside), lost (the track ended inside), unseen (an exit: the track ended inside and its id was
// found again outside; the occupancy already dropped with "lost"), coasted (the track ended
// while coasting, its predicted place across the line or out of the zone: the person left the
// view there, e.g. through a doorway). Crossed, unseen and coasted count as entries and exits;
// born and lost do not, so a track lost and found again inside a zone does not count twice.
struct ZoneEvent {
    size_t zone = 0;  // index into ZoneSet::zones
    std::string event;
    std::string how;
    int64_t track = 0;
    double time_s = 0;
    double x = 0, y = 0;
    double dwell_s = -1;  // on exit: time since the enter
    double late_s = 0;    // released this long after time_s: made while the track was tentative
};

struct ZoneCounts {
    int64_t entries = 0, exits = 0;  // lines: in, out
    int64_t visits = 0;              // exits with a dwell (count zones)
    double dwell_sum_s = 0;
};

struct LineSide {
    int side = 0;   // -1 right, +1 left
    Point2 anchor;  // last place it was clearly on that side
};

struct Visit {
    double entered_s = 0;
    Point2 at;  // last place seen inside
};

// What an ended track was to a zone, kept kRememberEndedS: the tracker's re-identification
// (pipeline.tracker.revive_s, 15 s) gives a person found again the lost track's id, and a
// crossing made while unseen is then counted.
struct EndedTrack {
    double ended_s = 0;
    int place = 0;  // count zones: +1 inside, -1 clearly outside, 0 neither
    Visit visit;    // inside: the visit that was open
    bool has_side = false;
    LineSide side;  // lines: the side it was last clearly on
    // A `coasted` crossing waits kHoldCoastedS: the tracker deletes a hidden track and, a few
    // scans later, gives the same id to the person found again where they really are; then it
    // was no crossing. held_side: where the crossing takes a line's side once counted.
    bool held = false;
    ZoneEvent held_event;
    LineSide held_side;
};
constexpr double kRememberEndedS = 20.0;
constexpr double kHoldCoastedS = 1.0;  // > a new track's confirmation (confirm_window scans)

struct ZoneTrackState {
    std::map<int64_t, Visit> inside;      // count zones
    std::set<int64_t> outside;            // count zones: tracks seen clearly outside
    std::map<int64_t, LineSide> sides;    // lines
    std::map<int64_t, EndedTrack> ended;  // tracks no longer listed, for kRememberEndedS
};

struct ZoneState {
    std::vector<ZoneTrackState> per_zone;
    std::vector<ZoneCounts> interval, total;
    std::set<int64_t> known;             // tracks of the last reported() call, to tell a birth
    std::set<int64_t> excluded;          // born inside an exclude zone: never reported
    std::map<int64_t, TrackPoint> last;  // every track of the last update(), to end them
    std::set<int64_t> tentative;         // tentative in the last update(): no occupancy yet
    std::map<int64_t, std::vector<ZoneEvent>> pending;  // events of tentative tracks
};

ZoneState make_state(const ZoneSet& zones);

// Which tracks an exclude zone hides (born inside one, or inside one now); true = report it.
// Updates the born-inside memory.
std::vector<bool> reported(const ZoneSet& zones, ZoneState& state,
                           const std::vector<TrackPoint>& tracks);
// One frame: the events it causes, counters updated. Tracks missing from `tracks` have ended
// (a tentative one silently: it never was anybody). A track confirmed now first releases the
// events it made while tentative, time_s theirs, late_s how long they waited.
std::vector<ZoneEvent> update(const ZoneSet& zones, ZoneState& state, double time_s,
                              const std::vector<TrackPoint>& tracks);
int64_t occupancy(const ZoneState& state, size_t zone);
// Starts a new interval (the COUNTS line has been written).
void next_interval(ZoneState& state);

}  // namespace persontrack::zones
