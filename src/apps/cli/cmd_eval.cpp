// `persontrack eval`: scores a TRACKS stream against simulator truth (see eval/metrics.h).
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "input_error.h"
#include "number_checks.h"
#include "persontrack/eval/metrics.h"
#include "persontrack/eval/site_frames.h"
#include "persontrack/eval/zone_score.h"
#include "persontrack/exit_codes.h"
#include "persontrack/zones/zones.h"

namespace persontrack::cli {
namespace {

struct EvalOptions {
    std::string truth, tracks;
    bool json = false;
    eval::ScoreParams params;
    bool with_coasting = false;
    bool breakdown = false;
    std::string events;
    std::string zones;         // --zones: score zone counting too
    std::string zone_events;   // --zone-events: the counted zone events of truth and tracks
    std::vector<double> site;  // --site X,Y,Z[,YAW[,PITCH,ROLL]]
};

// A daemon's tracks file with site.* set says so in its VERSION line: its positions are in the
// site frame already, and its pose is the one to put the truth in.
bool site_from_version(const std::string& path, zones::SitePose& pose) {
    std::ifstream in(path);
    std::string line;
    for (int i = 0; i < 20 && std::getline(in, line); ++i) {
        if (line.find("\"VERSION\"") == std::string::npos) continue;
        const auto j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || j.value("frame", "") != "site" || !j.contains("site")) return false;
        const auto& s = j["site"];
        pose = {s.value("x", 0.0),       s.value("y", 0.0),         s.value("z", 0.0),
                s.value("yaw_deg", 0.0), s.value("pitch_deg", 0.0), s.value("roll_deg", 0.0)};
        return true;
    }
    return false;
}

eval::ZoneScoreParams zone_params(const EvalOptions& o) {
    eval::ZoneScoreParams p;
    p.tracks_in_site = site_from_version(o.tracks, p.pose);
    if (p.tracks_in_site || o.site.empty()) return p;
    if (o.site.size() != 3 && o.site.size() != 4 && o.site.size() != 6)
        throw CliError(Problem::BadArgument, "--site", "expected X,Y,Z[,YAW[,PITCH,ROLL]]");
    p.pose.x = o.site[0];
    p.pose.y = o.site[1];
    p.pose.z = o.site[2];
    if (o.site.size() > 3) p.pose.yaw_deg = o.site[3];
    if (o.site.size() > 4) p.pose.pitch_deg = o.site[4], p.pose.roll_deg = o.site[5];
    return p;
}

zones::ZoneSet zones_of(const std::string& path) {
    require_file(path);
    try {
        return zones::load_zones(path);
    } catch (const zones::ZoneFileError& e) {
        throw CliError(Problem::BadInput, path, e.what());
    }
}

// A scorer must never report perfect results for missing input: a tracks file must hold TRACKS
// lines, and some of them must be frames of the truth.
void check_inputs(const EvalOptions& o, const std::vector<eval::TruthFrame>& truth,
                  const std::vector<eval::TrackFrame>& tracks, const eval::Metrics& m) {
    if (truth.empty()) throw CliError(Problem::BadInput, o.truth, "no truth frames");
    if (tracks.empty()) throw CliError(Problem::NoTracks, o.tracks);
    if (m.processed_frames == 0)
        throw CliError(Problem::BadInput, o.tracks,
                       std::to_string(tracks.size()) + " TRACKS lines (frame_id " +
                           std::to_string(tracks.front().frame_id) + ".." +
                           std::to_string(tracks.back().frame_id) +
                           "), none for a frame of the truth (frame_id " +
                           std::to_string(truth.front().frame_id) + ".." +
                           std::to_string(truth.back().frame_id) + "): a run of another capture?");
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw CliError(Problem::CannotCreate, path);
    f << text;
    if (!f.flush()) throw CliError(Problem::WriteFailed, path);
}

int run_eval(const EvalOptions& o) {
    try {
        eval::ScoreParams p = o.params;
        p.count_coasting = o.with_coasting;
        p.record_events = !o.events.empty();
        p.breakdown = o.breakdown;
        const auto truth = eval::read_truth(o.truth);
        auto tracks = eval::read_tracks(o.tracks);
        // A fused stream against a site truth: each line to the site frame of its inputs.
        const eval::SiteIndex site = eval::read_site_index(o.truth);
        if (!site.empty() && !eval::map_fused_frames(o.tracks, site, tracks))
            warn("eval", o.truth + " is a site truth but " + o.tracks +
                             " has no fused TRACKS lines (inputs): scored by frame_id");
        const eval::Metrics m = eval::score(truth, tracks, p);
        check_inputs(o, truth, tracks, m);
        if (!o.events.empty()) write_text(o.events, eval::events_jsonl(m));
        if (o.zones.empty()) {
            std::cout << (o.json ? eval::metrics_json(m) + "\n" : eval::metrics_text(m));
            return kExitOk;
        }
        const zones::ZoneSet set = zones_of(o.zones);
        const eval::ZoneMetrics zm = eval::score_zones(set, truth, tracks, zone_params(o));
        if (!o.zone_events.empty()) write_text(o.zone_events, eval::zone_events_jsonl(set, zm));
        if (o.json) {
            auto j = nlohmann::ordered_json::parse(eval::metrics_json(m));
            j["zones"] = nlohmann::ordered_json::parse(eval::zone_metrics_json(zm));
            std::cout << j.dump() << "\n";
        } else {
            std::cout << eval::metrics_text(m) << eval::zone_metrics_text(zm);
        }
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("eval", std::current_exception(), o.tracks);
    }
}

}  // namespace

void add_eval(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<EvalOptions>();
    auto* cmd = app.add_subcommand(
        "eval",
        "Score TRACKS lines against simulator truth: accuracy, precision, recall, F1, "
        "MOTA, MOTP, ID switches, track losses, frequency");
    cmd->add_option("--truth", o->truth, "Simulator truth (X.truth.jsonl)")->required();
    cmd->add_option("--tracks", o->tracks, "TRACKS lines from replay or the daemon")->required();
    cmd->add_flag("--json", o->json, "Print one JSON object instead of the text report");
    cmd->add_option("--gate", o->params.gate_m, "Match distance in the ground plane, metres")
        ->default_val(0.5)
        ->check(kPositive);
    cmd->add_option("--min-points", o->params.min_points,
                    "Returns a truth person needs to count as visible")
        ->default_val(20)
        ->check(kNonNegative);
    cmd->add_flag("--with-coasting", o->with_coasting,
                  "Also score coasting tracks (kept but not seen this scan) as detections");
    cmd->add_flag("--breakdown", o->breakdown,
                  "Also break recall down by range, points, stature and speed of the person, "
                  "and precision by range (JSON key \"breakdown\"; see eval/breakdown.h)");
    cmd->add_option("--events", o->events,
                    "Write every FP, FN, ID switch and loss as JSON lines to this file");
    cmd->add_option("--zones", o->zones,
                    "Also score zone counting: this zones file's events from the tracks against "
                    "those from the truth (docs/zones.md)");
    cmd->add_option("--site", o->site,
                    "With --zones: the sensor's pose X,Y,Z[,YAW[,PITCH,ROLL]] (m, degrees) for "
                    "sensor-frame tracks; a daemon's site-frame tracks file carries its own")
        ->delimiter(',')
        ->expected(3, 6);
    cmd->add_option("--zone-events", o->zone_events,
                    "With --zones: write every counted zone event of the truth and of the tracks "
                    "as JSON lines to this file, by time");
    cmd->callback([o, &exit_code] { exit_code = run_eval(*o); });
}

}  // namespace persontrack::cli
