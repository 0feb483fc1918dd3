// Scans from a scenario or a capture through the pipeline with debug output, up to the chosen
// scan, then its label picture.
#include "render_labels.h"

#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>

#include "capture_input.h"
#include "input_error.h"
#include "label_picture.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/sim/simulator.h"
#include "scene_picture.h"

namespace persontrack::cli {
namespace {

struct Chosen {
    perception::ScanPoints scan;
    perception::FrameResult result;
    sim::FrameTruth truth;
    bool have_truth = false;
    int index = -1;  // scans processed before it
};

// Each scan with its scenario truth (null for captures); return false to stop.
using ScanFn = std::function<bool(const perception::ScanPoints&, const sim::FrameTruth*)>;

// Feeds a scenario's frames; returns the frame count and sets the frame period.
int feed_scenario(const LabelRenderOptions& o, float& period, const ScanFn& each) {
    require_file(o.input);
    sim::Simulator simulator(sim::load_scenario(o.input), o.seed);
    period = float(simulator.frame_period_s());
    const auto lut = perception::make_point_lut(simulator.info());
    sim::SimFrame f;
    perception::ScanPoints points;
    for (int i = 0; i < simulator.frame_count(); ++i) {
        simulator.frame(i, f);
        perception::make_scan_points(f.scan, lut, points);
        if (!each(points, &f.truth)) break;
    }
    return simulator.frame_count();
}

void feed_capture(const LabelRenderOptions& o, float& period, const ScanFn& each) {
    const CaptureInput in = open_capture(o.input, o.meta);
    const ouster::SensorInfo& info = in.info;
    period = 1.f / float(std::max(info.frames_per_second, 1));
    const auto lut = perception::make_point_lut(info);
    perception::ScanPoints points;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& scan) {
        perception::make_scan_points(scan, lut, points);
        return each(points, nullptr);
    };
    judge_decoding("render", in, io::decode_capture(in.pcap, in.info, cb, in.lidar_port));
}

// The scans up to the chosen one through the pipeline with debug output.
struct Run {
    Chosen chosen, last;
    bool found = false;
    int scans = 0, frames = 0;  // scans processed; a scenario's frame count
};

Run run_pipeline(const LabelRenderOptions& o, perception::PipelineParams params) {
    params.debug = true;
    params.report_tentative = true;  // so labels and caption can tell tentative tracks
    const bool scenario = is_scenario(o.input);
    Run run;
    std::unique_ptr<perception::Pipeline> pipe;
    float period = 0.1f;
    auto each = [&](const perception::ScanPoints& s, const sim::FrameTruth* truth) {
        if (!pipe) {
            params.frame_period_s = period;
            pipe = std::make_unique<perception::Pipeline>(params);
        }
        const int index = run.scans++;
        perception::FrameResult r = pipe->process(s);
        const bool wanted = o.frame >= 0
                                ? (scenario ? index == o.frame : int64_t(s.frame_id) == o.frame)
                                : r.background_ready && r.persons > 0;
        Chosen& into = wanted ? run.chosen : run.last;
        into.scan = s;
        into.result = std::move(r);
        into.have_truth = truth != nullptr;
        if (truth) into.truth = *truth;
        into.index = index;
        run.found = wanted;
        return !wanted;
    };
    if (scenario)
        run.frames = feed_scenario(o, period, each);
    else
        feed_capture(o, period, each);
    return run;
}

// The scan to draw: the asked one, else the first with a person, else the last (said so).
Chosen pick(const LabelRenderOptions& o, Run& run) {
    if (run.scans == 0) throw CliError(Problem::NoScan, o.input);
    if (!run.found && o.frame >= 0) {
        if (is_scenario(o.input))
            throw CliError(Problem::FrameNotFound, o.input,
                           "--frame " + std::to_string(o.frame) + " is past the last frame (" +
                               std::to_string(run.frames - 1) + ")");
        throw CliError(Problem::FrameNotFound, o.input,
                       "no frame_id " + std::to_string(o.frame) + " in " +
                           std::to_string(run.scans) + " scans");
    }
    if (run.found) return std::move(run.chosen);
    warn("render", o.input +
                       ": no scan with a person once the model was ready; drawing the "
                       "last scan");
    return std::move(run.last);
}

std::string title_of(const Chosen& c) {
    const perception::FrameResult& r = c.result;
    return "frame_id " + std::to_string(r.frame_id) + " (scan " + std::to_string(c.index) + "): " +
           (c.index == 0         ? "first scan, full classification (model created)"
            : r.background_ready ? "model ready"
                                 : "model calibrating") +
           ", " + std::to_string(r.moving_points) + " moving points, " + std::to_string(r.objects) +
           " objects, " + std::to_string(r.persons) + " persons, " + tracks_summary(r);
}

// The persons' places for the default view: person objects, their tracks and the truth.
std::vector<std::pair<double, double>> persons_in(const Chosen& c) {
    std::vector<std::pair<double, double>> out;
    for (const auto& o : c.result.debug.objects)
        if (o.person) out.emplace_back(o.x, o.y);
    for (const auto& t : c.result.tracks) out.emplace_back(t.x, t.y);
    if (c.have_truth)
        for (const auto& p : c.truth.persons)
            if (p.visible) out.emplace_back(p.x, p.y);
    return out;
}

// What the picture says in words, one line per labelled object, for scripts and tests.
void print_labels(const Chosen& c) {
    const perception::FrameResult& r = c.result;
    for (const auto& o : r.debug.objects) {
        if (!labelled(o, r.debug.objects.size())) continue;
        const std::string track = track_text(r, o.track_id);
        std::printf("  %s%s at x %.2f y %.2f, %d points\n", o.person ? "PERSON" : "background",
                    track.empty() ? "" : ("  " + track).c_str(), o.x, o.y, o.points);
    }
}

}  // namespace

int run_render_labels(const LabelRenderOptions& o) {
    perception::PipelineParams params;
    try {
        params = perception::preset_params(o.preset);
    } catch (const std::invalid_argument& e) {
        return report("render", CliError(Problem::BadArgument, "--preset", e.what()));
    }
    Chosen chosen;
    try {
        Run run = run_pipeline(o, params);
        chosen = pick(o, run);
    } catch (const std::exception&) {
        return report_current("render", std::current_exception(), o.input);
    }
    for (const auto& t : o.truth_lines)
        if (!is_scenario(o.input) && t.frame_id == chosen.result.frame_id) {
            chosen.truth = t;
            chosen.have_truth = true;
        }
    LabelPictureInfo info;
    info.title = title_of(chosen);
    info.voxels = o.voxels;
    info.truth = chosen.have_truth ? &chosen.truth : nullptr;
    const sim::BevView view = o.fit ? view_around(persons_in(chosen)) : o.view;
    try {
        write_label_picture(view, chosen.scan, chosen.result, info, o.out);
    } catch (const std::runtime_error& e) {
        return report("render", CliError(Problem::CannotCreate, "", e.what()));
    }
    std::printf("%s -> %s\n", info.title.c_str(), o.out.c_str());
    print_labels(chosen);
    return kExitOk;
}

bool is_scenario(const std::string& path) {
    auto ends = [&](const char* t) {
        const std::string s(t);
        return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
    };
    return ends(".yaml") || ends(".yml");
}

}  // namespace persontrack::cli
