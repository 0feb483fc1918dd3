// `persontrack render`: bird's-eye PNG of one scan (from a capture or straight from a scenario)
// with the truth boxes.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/sim/render.h"
#include "persontrack/sim/simulator.h"
#include "render_input_error.h"
#include "render_labels.h"

namespace persontrack::cli {
namespace {

struct RenderOptions {
    std::string input, meta, truth, out;
    int frame = -1;  // pcap: frame_id (default the first scan); scenario: frame number
    uint64_t seed = 1;
    std::vector<double> extent{-1, 13, -7, 7};
    double px_per_m = 40;
    bool trail = false;
    bool labels = false, voxels = false;  // --labels: the pipeline's debug labels instead
    std::string preset = "default";
};

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Truth lines by frame index order; a missing file is an input error.
std::vector<sim::FrameTruth> read_truth(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(path + ": cannot be read");
    std::vector<sim::FrameTruth> out;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) continue;
        try {
            out.push_back(sim::parse_truth_line(line));
        } catch (const std::runtime_error& e) {
            throw std::domain_error(path + ":" + std::to_string(n) + ": " + e.what());
        }
    }
    return out;
}

void draw_trail(sim::Canvas& canvas, const std::vector<sim::FrameTruth>& truth) {
    for (const auto& t : truth)
        for (const auto& p : t.persons)
            if (p.visible) canvas.point(p.x, p.y, sim::id_colour(p.id), 1);
}

int render_labels(const RenderOptions& o, const sim::BevView& view) {
    LabelRenderOptions l;
    l.input = o.input;
    l.meta = o.meta;
    l.out = o.out;
    l.preset = o.preset;
    l.frame = o.frame;
    l.seed = o.seed;
    l.view = view;
    l.voxels = o.voxels;
    try {
        if (!o.truth.empty()) l.truth_lines = read_truth(o.truth);
    } catch (const std::invalid_argument& e) {
        std::cerr << "persontrack render: " << e.what() << "\n";
        return kExitNoInput;
    } catch (const std::domain_error& e) {
        std::cerr << "persontrack render: " << e.what() << "\n";
        return kExitDataErr;
    }
    return run_render_labels(l);
}

int run_render(const RenderOptions& o) {
    sim::BevView view;
    view.x_min = o.extent[0];
    view.x_max = o.extent[1];
    view.y_min = o.extent[2];
    view.y_max = o.extent[3];
    view.px_per_m = o.px_per_m;
    if (view.x_max <= view.x_min || view.y_max <= view.y_min ||
        view.width() * view.height() > 4e7) {
        std::cerr << "persontrack render: --extent: need x0 < x1 and y0 < y1 and a picture under "
                     "40 Mpixel\n";
        return kExitUsage;
    }
    if (o.labels) return render_labels(o, view);
    sim::Canvas canvas(view);
    canvas.grid(1.0, {238, 238, 238});
    std::vector<float> xyz;
    sim::FrameTruth truth;
    bool have_truth = false;
    std::vector<sim::FrameTruth> all_truth;
    try {
        if (ends_with(o.input, ".yaml") || ends_with(o.input, ".yml")) {
            sim::Simulator simulator(sim::load_scenario(o.input), o.seed);
            const int frame = std::max(0, o.frame);
            if (frame >= simulator.frame_count()) {
                std::cerr << "persontrack render: " << o.input << ": --frame " << frame
                          << " is past the last frame (" << simulator.frame_count() - 1 << ")\n";
                return kExitUsage;
            }
            sim::SimFrame f;
            if (o.trail)
                for (int i = 0; i < simulator.frame_count(); ++i) {
                    simulator.frame(i, f);
                    all_truth.push_back(f.truth);
                }
            simulator.frame(frame, f);
            const auto lut = ouster::make_xyz_lut(simulator.info());
            ouster::cartesian(f.scan, lut, xyz);
            truth = f.truth;
            have_truth = true;
        } else {
            std::string meta = o.meta;
            if (meta.empty())
                meta = std::filesystem::path(o.input).replace_extension(".json").string();
            const auto info = ouster::load_metadata(meta);
            const auto lut = ouster::make_xyz_lut(info);
            int seen = 0;
            bool found = false;
            uint16_t frame_id = 0, first = 0, last = 0;
            io::CaptureCallbacks cb;
            cb.on_scan = [&](const ouster::LidarScan& scan) {
                if (seen++ == 0) first = scan.frame_id;
                last = scan.frame_id;
                if (o.frame >= 0 && scan.frame_id != o.frame) return true;
                ouster::cartesian(scan, lut, xyz);
                frame_id = scan.frame_id;
                found = true;
                return false;
            };
            io::decode_capture(o.input, info, cb);
            if (!found) {
                std::cerr << "persontrack render: " << o.input << ": no frame_id " << o.frame
                          << " (" << seen << " scans, frames " << first << ".." << last << ")\n";
                return kExitUsage;
            }
            if (!o.truth.empty()) {
                all_truth = read_truth(o.truth);
                for (const auto& t : all_truth)
                    if (t.frame_id == frame_id) {
                        truth = t;
                        have_truth = true;
                        break;
                    }
                if (!have_truth)
                    std::cerr << "persontrack render: " << o.truth << ": no line for frame_id "
                              << frame_id << "\n";
            }
        }
    } catch (const std::exception&) {
        return render_input_error(std::current_exception());
    }
    sim::draw_points(canvas, xyz);
    if (o.trail) draw_trail(canvas, all_truth);
    if (have_truth) sim::draw_truth(canvas, truth);
    canvas.sensor_marker({0, 0, 0});
    try {
        canvas.write_png(o.out);
    } catch (const std::runtime_error& e) {
        std::cerr << "persontrack render: " << e.what() << "\n";
        return kExitCantCreat;
    }
    return kExitOk;
}

}  // namespace

void add_render(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<RenderOptions>();
    auto* cmd = app.add_subcommand(
        "render",
        "Bird's-eye PNG of one scan with truth boxes (from a pcap or a scenario YAML); with "
        "--labels, what the pipeline made of it (thesis Figs. 4.5, 4.6, 4.8)");
    cmd->footer(
        "With --labels the scans up to the chosen one run through the pipeline (model creation on "
        "the first scan, calibration, movement detection, segmentation, classification, "
        "tracking) and the picture shows its debug output: points coloured static (in the "
        "background model) / moving (background subtraction, Fig. 4.5) / person (Fig. 4.8) / "
        "ground; each object's box (red person, blue not; Fig. 4.6/4.8) with its label, track, "
        "the shape/normals/shadow votes (+ person, - background, 0 abstains) and its height, "
        "width, length; --voxels adds each super-voxel's outline. Without --frame it draws the "
        "first scan after calibration in which an object is classified person. The first scan "
        "(--frame 0 of a scenario) shows the model as created: everything static but persons.\n"
        "Examples:\n"
        "  persontrack render --labels tools/scenarios/baseline.yaml --frame 60 --out labels.png\n"
        "  persontrack render --labels capture.pcap --meta capture.json --voxels --out v.png");
    cmd->add_option("input", o->input, "Capture (X.pcap) or scenario (X.yaml)")->required();
    cmd->add_option("--meta", o->meta, "Sensor metadata JSON (default: X.json beside X.pcap)");
    cmd->add_option("--truth", o->truth, "Simulator truth JSONL, matched by frame_id");
    cmd->add_option("--frame", o->frame,
                    "The sensor frame_id to draw (default: the first scan; with --labels the "
                    "first scan with a person once the model is ready); for a scenario, the "
                    "frame number")
        ->check(CLI::Range(0, 65535));
    cmd->add_option("--out", o->out, "PNG file to write")->required();
    cmd->add_option("--seed", o->seed, "Noise seed when rendering a scenario")->default_val(1);
    cmd->add_option("--extent", o->extent, "View x0 x1 y0 y1 in sensor-frame metres")
        ->expected(4)
        ->default_str("-1 13 -7 7");
    cmd->add_option("--px-per-m", o->px_per_m, "Pixels per metre")
        ->default_val(40)
        ->check(CLI::Range(2.0, 400.0));
    auto* trail =
        cmd->add_flag("--trail", o->trail, "Also dot every truth person position of the run");
    auto* labels = cmd->add_flag("--labels", o->labels,
                                 "Draw the pipeline's point labels, objects, votes and labels");
    labels->excludes(trail);
    cmd->add_flag("--voxels", o->voxels, "With --labels: also outline every object's super-voxels")
        ->needs(labels);
    cmd->add_option("--preset", o->preset, "With --labels: pipeline preset, default or paper")
        ->default_val("default")
        ->needs(labels);
    cmd->callback([o, &exit_code] { exit_code = run_render(*o); });
}

}  // namespace persontrack::cli
