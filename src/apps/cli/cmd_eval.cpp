// `persontrack eval`: scores a TRACKS stream against simulator truth (see eval/metrics.h).
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "input_error.h"
#include "persontrack/eval/metrics.h"
#include "persontrack/exit_codes.h"

namespace persontrack::cli {
namespace {

struct EvalOptions {
    std::string truth, tracks;
    bool json = false;
    eval::ScoreParams params;
    bool with_coasting = false;
    bool breakdown = false;
    std::string events;
};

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

void write_events(const std::string& path, const eval::Metrics& m) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw CliError(Problem::CannotCreate, path);
    f << eval::events_jsonl(m);
    if (!f.flush()) throw CliError(Problem::WriteFailed, path);
}

int run_eval(const EvalOptions& o) {
    try {
        eval::ScoreParams p = o.params;
        p.count_coasting = o.with_coasting;
        p.record_events = !o.events.empty();
        p.breakdown = o.breakdown;
        const auto truth = eval::read_truth(o.truth);
        const auto tracks = eval::read_tracks(o.tracks);
        const eval::Metrics m = eval::score(truth, tracks, p);
        check_inputs(o, truth, tracks, m);
        if (!o.events.empty()) write_events(o.events, m);
        std::cout << (o.json ? eval::metrics_json(m) + "\n" : eval::metrics_text(m));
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
        ->check(CLI::PositiveNumber);
    cmd->add_option("--min-points", o->params.min_points,
                    "Returns a truth person needs to count as visible")
        ->default_val(20)
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--with-coasting", o->with_coasting,
                  "Also score coasting tracks (kept but not seen this scan) as detections");
    cmd->add_flag("--breakdown", o->breakdown,
                  "Also break recall down by range, points, stature and speed of the person, "
                  "and precision by range (JSON key \"breakdown\"; see eval/breakdown.h)");
    cmd->add_option("--events", o->events,
                    "Write every FP, FN, ID switch and loss as JSON lines to this file");
    cmd->callback([o, &exit_code] { exit_code = run_eval(*o); });
}

}  // namespace persontrack::cli
