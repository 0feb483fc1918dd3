// Legend layout: one pass that both measures (for the canvas size) and draws.
#include "legend.h"

namespace persontrack::cli {
namespace {

constexpr int kPad = 6;      // left and right margin, pixels
constexpr int kSwatch = 10;  // swatch square
constexpr int kGap = 12;     // between entries on a line

void swatch(sim::Canvas& c, int col, int row, sim::Rgb colour) {
    for (int r = row - kSwatch + 1; r <= row; ++r)
        for (int k = col; k < col + kSwatch; ++k) c.pixel(k, r, colour);
}

// Walks the legend line by line; draws when canvas is given. Returns the rows used below top.
int layout(const Legend& lg, int width, const TextPainter& text, sim::Canvas* canvas, int top) {
    const int lh = text.line_height(), usable = std::max(1, width - 2 * kPad);
    const auto measure = [&](const std::string& s) { return text.width(s); };
    int row = top + lh + 2;  // baseline of the current line
    auto lines = [&](const std::string& s) {
        for (const auto& line : sim::wrap_words(s, usable, measure)) {
            if (canvas) text.draw(*canvas, kPad, row, line, {0, 0, 0});
            row += lh;
        }
    };
    lines(lg.caption);
    for (const auto& group : lg.groups) {
        int col = kPad;
        for (const auto& e : group) {
            const int w = kSwatch + 4 + text.width(e.text);
            if (col > kPad && col + w > width - kPad) {  // next line
                col = kPad;
                row += lh;
            }
            if (canvas) {
                swatch(*canvas, col, row, e.colour);
                text.draw(*canvas, col + kSwatch + 4, row, e.text, {0, 0, 0});
            }
            col += w + kGap;
        }
        row += lh;
    }
    for (const auto& n : lg.notes) lines(n);
    return row - lh + 6 - top;
}

}  // namespace

int legend_height(const Legend& legend, int width, const TextPainter& text) {
    return layout(legend, width, text, nullptr, 0);
}

void draw_legend(sim::Canvas& c, int top, const Legend& legend, const TextPainter& text) {
    for (int r = top; r < c.height(); ++r)
        for (int k = 0; k < c.width(); ++k) c.pixel(k, r, {255, 255, 255});
    for (int k = 0; k < c.width(); ++k) c.pixel(k, top, {120, 120, 120});
    layout(legend, c.width(), text, &c, top);
}

}  // namespace persontrack::cli
