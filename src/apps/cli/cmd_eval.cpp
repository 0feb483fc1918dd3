// `persontrack eval`: scores a TRACKS stream against simulator truth (see eval/metrics.h).
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "persontrack/eval/metrics.h"
#include "persontrack/exit_codes.h"

namespace persontrack::cli {
namespace {

struct EvalOptions {
    std::string truth, tracks;
    bool json = false;
    eval::ScoreParams params;
    bool with_coasting = false;
    std::string events;
};

int run_eval(const EvalOptions& o) {
    try {
        eval::ScoreParams p = o.params;
        p.count_coasting = o.with_coasting;
        p.record_events = !o.events.empty();
        const auto truth = eval::read_truth(o.truth);
        const auto tracks = eval::read_tracks(o.tracks);
        if (truth.empty()) {
            std::cerr << "persontrack eval: " << o.truth << ": no truth frames\n";
            return kExitDataErr;
        }
        const eval::Metrics m = eval::score(truth, tracks, p);
        if (!o.events.empty()) {
            std::ofstream f(o.events, std::ios::binary | std::ios::trunc);
            f << eval::events_jsonl(m);
            if (!f.flush()) {
                std::cerr << "persontrack eval: " << o.events << ": cannot write\n";
                return kExitCantCreat;
            }
        }
        std::cout << (o.json ? eval::metrics_json(m) + "\n" : eval::metrics_text(m));
        return kExitOk;
    } catch (const eval::NoInputError& e) {
        std::cerr << "persontrack eval: " << e.what() << "\n";
        return kExitNoInput;
    } catch (const eval::InputError& e) {
        std::cerr << "persontrack eval: " << e.what() << "\n";
        return kExitDataErr;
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
    cmd->add_option("--events", o->events,
                    "Write every FP, FN, ID switch and loss as JSON lines to this file");
    cmd->callback([o, &exit_code] { exit_code = run_eval(*o); });
}

}  // namespace persontrack::cli
