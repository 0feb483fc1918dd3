// The legend strip below a bird's-eye picture: a caption and colour swatches with their
// meaning, wrapped to the picture's width so nothing is cut at the edge.
#pragma once

#include <string>
#include <vector>

#include "bev_text.h"
#include "persontrack/sim/render.h"

namespace persontrack::cli {

struct LegendEntry {
    sim::Rgb colour;
    std::string text;
};

struct Legend {
    std::string caption;                           // wrapped at spaces
    std::vector<std::vector<LegendEntry>> groups;  // each group starts a new line
    std::vector<std::string> notes;                // plain lines after the swatches, wrapped
};

// Pixel rows the legend needs on a picture `width` pixels wide.
int legend_height(const Legend& legend, int width, const TextPainter& text);
// Draws it on a white strip from row `top` to the bottom of the canvas.
void draw_legend(sim::Canvas& canvas, int top, const Legend& legend, const TextPainter& text);

}  // namespace persontrack::cli
