// `persontrack render --labels`: runs the pipeline up to one scan and draws its debug labels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "persontrack/sim/render.h"
#include "persontrack/sim/truth.h"

namespace persontrack::cli {

struct LabelRenderOptions {
    std::string input, meta, truth, out, preset = "default";
    int frame = -1;  // pcap: frame_id; scenario: frame number; -1: first scan with a person
    uint64_t seed = 1;
    sim::BevView view;
    bool voxels = false;
    bool fit = false;  // frame the persons instead of `view` (cmd_render's default)
    std::vector<sim::FrameTruth> truth_lines;  // a capture's truth (--truth), matched by frame_id
};

// Returns an exit code; errors are one line on stderr.
int run_render_labels(const LabelRenderOptions& o);

// X.yaml / X.yml: a scenario to simulate; anything else is read as a capture.
bool is_scenario(const std::string& path);

}  // namespace persontrack::cli
