// ZONE and COUNTS lines (zone_json.h).
#include "persontrack/zones/zone_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "persontrack/output/track_json.h"

namespace persontrack::zones {
namespace {

using Json = nlohmann::ordered_json;

double r3(double v) { return std::isfinite(v) ? std::round(v * 1000) / 1000 : 0.0; }

Json zone_counts(const Zone& z, const ZoneCounts& now, const ZoneCounts& total, int64_t occupancy) {
    Json j;
    j["zone"] = z.name;
    j["kind"] = to_string(z.kind);
    if (z.kind == ZoneKind::Line) {
        j["in"] = now.entries;
        j["out"] = now.exits;
        j["in_total"] = total.entries;
        j["out_total"] = total.exits;
        return j;
    }
    j["occupancy"] = occupancy;
    j["entries"] = now.entries;
    j["exits"] = now.exits;
    j["entries_total"] = total.entries;
    j["exits_total"] = total.exits;
    j["visits"] = now.visits;
    j["dwell_mean_s"] = now.visits ? r3(now.dwell_sum_s / double(now.visits)) : 0.0;
    j["dwell_mean_total_s"] = total.visits ? r3(total.dwell_sum_s / double(total.visits)) : 0.0;
    return j;
}

}  // namespace

std::string zone_line(const ZoneSet& zones, const ZoneEvent& e, const FrameRef& at) {
    const Zone& z = zones.zones[e.zone];
    Json j;
    j["class"] = "ZONE";
    j["time"] = output::iso_time(at.host_time_ns);
    j["frame_id"] = at.frame_id;
    j["sensor_time_ns"] = std::to_string(at.sensor_time_ns);
    j["zone"] = z.name;
    j["kind"] = to_string(z.kind);
    j["event"] = e.event;
    j["how"] = e.how;
    j["track"] = e.track;
    j["x"] = r3(e.x);
    j["y"] = r3(e.y);
    if (e.dwell_s >= 0) j["dwell_s"] = r3(e.dwell_s);
    if (e.late_s > 0) j["late_s"] = r3(e.late_s);  // made while the track was tentative
    return j.dump();
}

std::string counts_line(const ZoneSet& zones, const ZoneState& state, uint64_t host_time_ns,
                        double interval_s) {
    Json j;
    j["class"] = "COUNTS";
    j["time"] = output::iso_time(host_time_ns);
    j["interval_s"] = r3(interval_s);
    Json list = Json::array();
    for (size_t i = 0; i < zones.zones.size(); ++i)
        if (zones.zones[i].kind != ZoneKind::Exclude)
            list.push_back(zone_counts(zones.zones[i], state.interval[i], state.total[i],
                                       occupancy(state, i)));
    j["zones"] = std::move(list);
    return j.dump();
}

}  // namespace persontrack::zones
