// `persontrack render`: bird's-eye PNG of one scan (from a capture or straight from a scenario)
// with the truth boxes.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "capture_input.h"
#include "commands.h"
#include "input_error.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/sim/render.h"
#include "persontrack/sim/simulator.h"
#include "render_labels.h"
#include "scene_picture.h"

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
    bool fit = true;  // neither --extent nor --px-per-m: frame the persons (view_around)
};

// Truth lines by frame index order; a missing file is an input error.
std::vector<sim::FrameTruth> read_truth(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw CliError(Problem::MissingInput, path, "cannot be read");
    std::vector<sim::FrameTruth> out;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) continue;
        try {
            out.push_back(sim::parse_truth_line(line));
        } catch (const std::runtime_error& e) {
            throw CliError(Problem::BadInput, path + ":" + std::to_string(n), e.what());
        }
    }
    return out;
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
    l.fit = o.fit;
    l.voxels = o.voxels;
    try {
        if (!o.truth.empty()) l.truth_lines = read_truth(o.truth);
    } catch (const CliError& e) {
        return report("render", e);
    }
    return run_render_labels(l);
}

// What the plain picture shows: the scan's points and, when known, the truth of its frame.
struct Scene {
    std::vector<float> xyz;
    std::string caption;
    sim::FrameTruth truth;
    bool have_truth = false;
    std::vector<sim::FrameTruth> all_truth;  // the trail
};

Scene scenario_scene(const RenderOptions& o) {
    Scene sc;
    require_file(o.input);
    sim::Simulator simulator(sim::load_scenario(o.input), o.seed);
    const int frame = std::max(0, o.frame);
    if (frame >= simulator.frame_count())
        throw CliError(Problem::FrameNotFound, o.input,
                       "--frame " + std::to_string(frame) + " is past the last frame (" +
                           std::to_string(simulator.frame_count() - 1) + ")");
    sim::SimFrame f;
    if (o.trail)
        for (int i = 0; i < simulator.frame_count(); ++i) {
            simulator.frame(i, f);
            sc.all_truth.push_back(f.truth);
        }
    simulator.frame(frame, f);
    ouster::cartesian(f.scan, ouster::make_xyz_lut(simulator.info()), sc.xyz);
    sc.caption = o.input + ", frame " + std::to_string(frame) + " (frame_id " +
                 std::to_string(f.truth.frame_id) + ")";
    sc.truth = f.truth;
    sc.have_truth = true;
    return sc;
}

Scene capture_scene(const RenderOptions& o) {
    Scene sc;
    const CaptureInput in = open_capture(o.input, o.meta);
    const auto lut = ouster::make_xyz_lut(in.info);
    bool found = false;
    int first = -1, last = -1;
    uint32_t frame_id = 0;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& scan) {
        if (first < 0) first = scan.frame_id;
        last = scan.frame_id;
        if (o.frame >= 0 && int64_t(scan.frame_id) != o.frame) return true;
        ouster::cartesian(scan, lut, sc.xyz);
        frame_id = scan.frame_id;
        found = true;
        return false;
    };
    judge_decoding("render", in, io::decode_capture(in.pcap, in.info, cb, in.lidar_port));
    if (!found)
        throw CliError(Problem::FrameNotFound, o.input,
                       "no frame_id " + std::to_string(o.frame) + " (frames " +
                           std::to_string(first) + ".." + std::to_string(last) + ")");
    sc.caption = o.input + ", frame_id " + std::to_string(frame_id);
    if (o.truth.empty()) return sc;
    sc.all_truth = read_truth(o.truth);
    for (const auto& t : sc.all_truth)
        if (t.frame_id == frame_id) {
            sc.truth = t;
            sc.have_truth = true;
            return sc;
        }
    warn("render", o.truth + ": no line for frame_id " + std::to_string(frame_id));
    return sc;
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
    Scene sc;
    try {
        sc = is_scenario(o.input) ? scenario_scene(o) : capture_scene(o);
    } catch (const std::exception&) {
        return report_current("render", std::current_exception(), o.input);
    }
    std::vector<std::pair<double, double>> persons;
    if (sc.have_truth)
        for (const auto& p : sc.truth.persons) persons.emplace_back(p.x, p.y);
    ScenePicture pic;
    pic.caption = sc.caption + ": " + std::to_string(persons.size()) + " truth persons";
    pic.xyz = &sc.xyz;
    pic.truth = sc.have_truth ? &sc.truth : nullptr;
    pic.trail = o.trail ? &sc.all_truth : nullptr;
    try {
        write_scene_picture(pic, o.fit ? view_around(persons) : view, o.out);
    } catch (const std::runtime_error& e) {
        return report("render", CliError(Problem::CannotCreate, "", e.what()));
    }
    std::printf("%s -> %s\n", pic.caption.c_str(), o.out.c_str());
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
    auto* extent = cmd->add_option("--extent", o->extent,
                                   "View x0 x1 y0 y1 in sensor-frame metres (default: the persons' "
                                   "area with 2.5 m around it, else -1 13 -7 7)")
                       ->expected(4);
    auto* scale = cmd->add_option("--px-per-m", o->px_per_m,
                                  "Pixels per metre (default: 840 pixels across the view; 40 with "
                                  "--extent)")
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
    cmd->callback([o, extent, scale, &exit_code] {
        o->fit = extent->count() == 0 && scale->count() == 0;
        exit_code = run_render(*o);
    });
}

}  // namespace persontrack::cli
