// Text on a bird's-eye canvas (object labels, legends) through FreeType, with the font that
// fontconfig picks for "DejaVu Sans"; pictures stay readable without text if no font is found.
#pragma once

#include <memory>
#include <string>

#include "persontrack/sim/render.h"

namespace persontrack::cli {

class TextPainter {
public:
    explicit TextPainter(int pixel_height = 12);
    ~TextPainter();
    TextPainter(const TextPainter&) = delete;
    TextPainter& operator=(const TextPainter&) = delete;

    bool ok() const;                   // false when no font could be loaded
    const std::string& error() const;  // why not, one line
    // Draws `text` with its baseline's left end at pixel (col, row); returns the advance width.
    int draw(sim::Canvas& canvas, int col, int row, const std::string& text, sim::Rgb c) const;
    // The advance width draw() would return, without drawing (an estimate without a font).
    int width(const std::string& text) const;
    int line_height() const { return pixel_height_ + 3; }

private:
    struct Face;
    std::unique_ptr<Face> face_;
    int pixel_height_;
    std::string error_;
};

}  // namespace persontrack::cli
