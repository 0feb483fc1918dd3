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

// An object's track as its label says it: "" when it has none, else "track 11 (tentative)".
std::string track_text(const perception::FrameResult& r, int track_id);
// "3 tracks (1 confirmed, 1 coasting, 1 tentative)", counting what the labels show.
std::string tracks_summary(const perception::FrameResult& r);
// The objects that get a text label (all on a moving-object frame; on a full scan only persons
// and those the shape voter called person, or thousands would bury the picture).
bool labelled(const perception::DebugObject& o, size_t objects);

// Draws the map `map` of the scan with its objects and labels, and the legend strip below it,
// and writes the PNG (runtime_error naming the file when it cannot be written).
void write_label_picture(const sim::BevView& map, const perception::ScanPoints& scan,
                         const perception::FrameResult& result, const LabelPictureInfo& info,
                         const std::string& out);

}  // namespace persontrack::cli
