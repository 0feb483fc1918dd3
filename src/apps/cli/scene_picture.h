// `persontrack render` without --labels: a scan's points by height with the truth boxes, and a
// legend that says what the colours mean.
#pragma once

#include <string>
#include <vector>

#include "persontrack/sim/render.h"
#include "persontrack/sim/truth.h"

namespace persontrack::cli {

// The default view when the command line gives neither --extent nor --px-per-m: the persons'
// area with room around them, large enough that a person is tens of pixels across.
sim::BevView view_around(const std::vector<std::pair<double, double>>& persons);

struct ScenePicture {
    std::string caption;
    const std::vector<float>* xyz = nullptr;              // the scan's points
    const sim::FrameTruth* truth = nullptr;               // its frame's truth, if known
    const std::vector<sim::FrameTruth>* trail = nullptr;  // --trail: every frame's truth
};

// Draws the picture on `view` plus the legend strip and writes the PNG (runtime_error naming the
// file when it cannot be written).
void write_scene_picture(const ScenePicture& p, const sim::BevView& view, const std::string& out);

}  // namespace persontrack::cli
