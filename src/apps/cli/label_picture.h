// The thesis's Figures 4.5, 4.6 and 4.8 from the pipeline's own debug output: points coloured by
// label, each object's box with its votes, label and dimensions, optionally its voxels.
#pragma once

#include <string>

#include "bev_text.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/sim/render.h"
#include "persontrack/sim/truth.h"

namespace persontrack::cli {

// Point colours (exact, so tests and users can pick them out of the PNG).
constexpr sim::Rgb kBackgroundColour{225, 110, 110};  // static (Fig. 4.5 red)
constexpr sim::Rgb kMovingColour{40, 170, 60};        // background subtraction's output (green)
constexpr sim::Rgb kPersonColour{160, 32, 240};       // classified person (Fig. 4.8 violet)
constexpr sim::Rgb kGroundColour{210, 210, 210};
constexpr sim::Rgb kPersonBox{220, 20, 20};      // objects: red person (Fig. 4.8 top)
constexpr sim::Rgb kBackgroundBox{30, 80, 220};  // blue background
constexpr sim::Rgb kTruthColour{90, 90, 90};

struct LabelPictureInfo {
    std::string title;  // e.g. "frame_id 612 (scan 61), model ready"
    bool voxels = false;
    const sim::FrameTruth* truth = nullptr;  // grey boxes and 0.5 m match circles if given
};

// Rows of the legend strip below the map (pixels): a canvas for a map of `map` gets this many
// extra rows at the bottom.
int legend_rows(const TextPainter& text);

// Draws everything onto `canvas`, whose view is `map` extended downwards by legend_rows().
void draw_label_picture(sim::Canvas& canvas, const sim::BevView& map,
                        const perception::ScanPoints& scan, const perception::DebugFrame& debug,
                        const LabelPictureInfo& info, const TextPainter& text);

}  // namespace persontrack::cli
