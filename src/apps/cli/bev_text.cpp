// FreeType glyphs blended into the canvas; the font file comes from fontconfig.
#include "bev_text.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H

namespace persontrack::cli {

struct TextPainter::Face {
    FT_Library lib = nullptr;
    FT_Face face = nullptr;
    ~Face() {
        if (face) FT_Done_Face(face);
        if (lib) FT_Done_FreeType(lib);
    }
};

namespace {

// The file fontconfig matches to the pattern, empty if none.
std::string font_file(const char* pattern) {
    std::string out;
    FcConfig* config = FcInitLoadConfigAndFonts();
    if (!config) return out;
    FcPattern* pat = FcNameParse(reinterpret_cast<const FcChar8*>(pattern));
    FcConfigSubstitute(config, pat, FcMatchPattern);
    FcDefaultSubstitute(pat);
    FcResult result;
    FcPattern* match = FcFontMatch(config, pat, &result);
    FcChar8* file = nullptr;
    if (match && FcPatternGetString(match, FC_FILE, 0, &file) == FcResultMatch)
        out = reinterpret_cast<const char*>(file);
    if (match) FcPatternDestroy(match);
    FcPatternDestroy(pat);
    FcConfigDestroy(config);
    return out;
}

}  // namespace

TextPainter::TextPainter(int pixel_height) : face_(new Face), pixel_height_(pixel_height) {
    const std::string file = font_file("DejaVu Sans:style=Book");
    if (file.empty()) {
        error_ = "no font found by fontconfig (install fonts-dejavu-core)";
    } else if (FT_Init_FreeType(&face_->lib) != 0) {
        error_ = "FreeType could not start";
    } else if (FT_New_Face(face_->lib, file.c_str(), 0, &face_->face) != 0) {
        face_->face = nullptr;
        error_ = file + ": FreeType cannot read this font";
    } else {
        FT_Set_Pixel_Sizes(face_->face, 0, FT_UInt(pixel_height));
    }
}

TextPainter::~TextPainter() = default;

bool TextPainter::ok() const { return face_ && face_->face; }
const std::string& TextPainter::error() const { return error_; }

int TextPainter::draw(sim::Canvas& canvas, int col, int row, const std::string& text,
                      sim::Rgb c) const {
    if (!ok()) return 0;
    FT_Face face = face_->face;
    const auto& rgb = canvas.rgb();
    int pen = col;
    for (unsigned char ch : text) {  // labels are ASCII
        if (FT_Load_Char(face, ch, FT_LOAD_RENDER) != 0) continue;
        const FT_GlyphSlot g = face->glyph;
        const FT_Bitmap& bm = g->bitmap;
        for (unsigned r = 0; r < bm.rows; ++r)
            for (unsigned k = 0; k < bm.width; ++k) {
                const int a = bm.buffer[r * unsigned(bm.pitch) + k];
                if (a == 0) continue;
                const int x = pen + g->bitmap_left + int(k), y = row - g->bitmap_top + int(r);
                if (x < 0 || y < 0 || x >= canvas.width() || y >= canvas.height()) continue;
                // Blend coverage over what is there, so glyph edges stay smooth.
                const uint8_t* under = &rgb[(size_t(y) * canvas.width() + x) * 3];
                auto mix = [a](uint8_t fg, uint8_t bg) {
                    return uint8_t((fg * a + bg * (255 - a)) / 255);
                };
                canvas.pixel(x, y, {mix(c.r, under[0]), mix(c.g, under[1]), mix(c.b, under[2])});
            }
        pen += int(g->advance.x >> 6);
    }
    return pen - col;
}

int TextPainter::width(const std::string& text) const {
    if (!ok()) return int(text.size()) * pixel_height_ * 6 / 10;
    int pen = 0;
    for (unsigned char ch : text)
        if (FT_Load_Char(face_->face, ch, FT_LOAD_DEFAULT) == 0)
            pen += int(face_->face->glyph->advance.x >> 6);
    return pen;
}

}  // namespace persontrack::cli
