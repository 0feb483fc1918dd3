// Scans from a scenario or a capture through the pipeline with debug output, up to the chosen
// scan, then its label picture.
#include "render_labels.h"

#include <cstdio>
#include <functional>
#include <iostream>

#include "label_picture.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/sim/simulator.h"
#include "render_input_error.h"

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

bool is_scenario(const std::string& path) {
    auto ends = [&](const char* t) {
        const std::string s(t);
        return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
    };
    return ends(".yaml") || ends(".yml");
}

// Feeds a scenario's frames; returns the frame count and sets the frame period.
int feed_scenario(const LabelRenderOptions& o, float& period, const ScanFn& each) {
    sim::Simulator simulator(sim::load_scenario(o.input), o.seed);
    period = float(simulator.frame_period_s());
    const auto lut = ouster::make_xyz_lut(simulator.info());
    sim::SimFrame f;
    perception::ScanPoints points;
    for (int i = 0; i < simulator.frame_count(); ++i) {
        simulator.frame(i, f);
        perception::make_scan_points(f.scan, lut, simulator.info().pixel_shift_by_row, points);
        if (!each(points, &f.truth)) break;
    }
    return simulator.frame_count();
}

void feed_capture(const LabelRenderOptions& o, float& period, const ScanFn& each) {
    const std::string meta = io::metadata_path_for(o.input, o.meta);
    if (meta.empty())
        throw std::invalid_argument(o.input +
                                    ": no metadata (give --meta or put X.json beside it)");
    const auto info = ouster::load_metadata(meta);
    period = 1.f / float(std::max(info.frames_per_second, 1));
    const auto lut = ouster::make_xyz_lut(info);
    perception::ScanPoints points;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& scan) {
        perception::make_scan_points(scan, lut, info.pixel_shift_by_row, points);
        return each(points, nullptr);
    };
    io::decode_capture(o.input, info, cb);
}

}  // namespace

int run_render_labels(const LabelRenderOptions& o) {
    perception::PipelineParams params;
    try {
        params = perception::preset_params(o.preset);
    } catch (const std::invalid_argument& e) {
        std::cerr << "persontrack render: --preset: " << e.what() << "\n";
        return kExitUsage;
    }
    params.debug = true;
    const bool scenario = is_scenario(o.input);
    Chosen chosen, last;
    bool found = false;
    int scans = 0, frames = 0;
    std::unique_ptr<perception::Pipeline> pipe;
    float period = 0.1f;
    auto each = [&](const perception::ScanPoints& s, const sim::FrameTruth* truth) {
        if (!pipe) {
            params.frame_period_s = period;
            pipe = std::make_unique<perception::Pipeline>(params);
        }
        const int index = scans++;
        perception::FrameResult r = pipe->process(s);
        const bool wanted = o.frame >= 0 ? (scenario ? index == o.frame : s.frame_id == o.frame)
                                         : r.background_ready && r.persons > 0;
        Chosen& into = wanted ? chosen : last;
        into.scan = s;
        into.result = std::move(r);
        into.have_truth = truth != nullptr;
        if (truth) into.truth = *truth;
        into.index = index;
        found = wanted;
        return !wanted;
    };
    try {
        if (scenario)
            frames = feed_scenario(o, period, each);
        else
            feed_capture(o, period, each);
    } catch (const std::exception&) {
        return render_input_error(std::current_exception());
    }
    if (scans == 0) {
        std::cerr << "persontrack render: " << o.input << ": no complete scan\n";
        return kExitDataErr;
    }
    if (!found && o.frame >= 0) {
        if (scenario)
            std::cerr << "persontrack render: " << o.input << ": --frame " << o.frame
                      << " is past the last frame (" << frames - 1 << ")\n";
        else
            std::cerr << "persontrack render: " << o.input << ": no frame_id " << o.frame << " in "
                      << scans << " scans\n";
        return kExitUsage;
    }
    if (!found) {
        std::cerr << "persontrack render: " << o.input
                  << ": no scan with a person once the model was ready; drawing the last scan\n";
        chosen = std::move(last);
    }

    for (const auto& t : o.truth_lines)
        if (!scenario && t.frame_id == chosen.result.frame_id) {
            chosen.truth = t;
            chosen.have_truth = true;
        }

    TextPainter text(12);
    if (!text.ok())
        std::cerr << "persontrack render: no text on the picture: " << text.error() << "\n";
    sim::BevView with_legend = o.view;
    with_legend.x_min -= legend_rows(text) / o.view.px_per_m;
    sim::Canvas canvas(with_legend);
    const perception::FrameResult& r = chosen.result;
    char title[200];
    std::snprintf(title, sizeof title,
                  "frame_id %u (scan %d): %s, %d moving points, %d objects, %d persons, %zu tracks",
                  unsigned(r.frame_id), chosen.index,
                  chosen.index == 0    ? "first scan, full classification (model created)"
                  : r.background_ready ? "model ready"
                                       : "model calibrating",
                  r.moving_points, r.objects, r.persons, r.tracks.size());
    LabelPictureInfo info;
    info.title = title;
    info.voxels = o.voxels;
    info.truth = chosen.have_truth ? &chosen.truth : nullptr;
    draw_label_picture(canvas, o.view, chosen.scan, r.debug, info, text);
    try {
        canvas.write_png(o.out);
    } catch (const std::runtime_error& e) {
        std::cerr << "persontrack render: " << e.what() << "\n";
        return kExitCantCreat;
    }
    std::printf("%s -> %s\n", title, o.out.c_str());
    return kExitOk;
}

}  // namespace persontrack::cli
