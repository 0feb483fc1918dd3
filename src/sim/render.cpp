// Bird's-eye canvas: sensor-frame metres to pixels, simple rasterisation, PNG via libpng.
#include "persontrack/sim/render.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace persontrack::sim {

int BevView::width() const { return std::max(1, int(std::lround((y_max - y_min) * px_per_m))); }
int BevView::height() const { return std::max(1, int(std::lround((x_max - x_min) * px_per_m))); }

bool BevView::to_pixel(double x, double y, int& col, int& row) const {
    col = int(std::floor((y_max - y) * px_per_m));  // +y (left of the sensor) to the left
    row = int(std::floor((x_max - x) * px_per_m));  // +x (ahead) up the image
    return col >= 0 && row >= 0 && col < width() && row < height();
}

Canvas::Canvas(const BevView& view, Rgb background)
    : view_(view), w_(view.width()), h_(view.height()), rgb_(size_t(w_) * h_ * 3) {
    for (size_t i = 0; i < rgb_.size(); i += 3) {
        rgb_[i] = background.r;
        rgb_[i + 1] = background.g;
        rgb_[i + 2] = background.b;
    }
}

void Canvas::pixel(int col, int row, Rgb c) {
    if (col < 0 || row < 0 || col >= w_ || row >= h_) return;
    uint8_t* p = &rgb_[(size_t(row) * w_ + col) * 3];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
}

void Canvas::point(double x, double y, Rgb c, int size) {
    int col, row;
    view_.to_pixel(x, y, col, row);
    const int lo = -(size - 1) / 2;
    for (int dr = lo; dr < lo + size; ++dr)
        for (int dc = lo; dc < lo + size; ++dc) pixel(col + dc, row + dr, c);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c) {
    int c0, r0, c1, r1;
    view_.to_pixel(x0, y0, c0, r0);
    view_.to_pixel(x1, y1, c1, r1);
    const int steps = std::max({std::abs(c1 - c0), std::abs(r1 - r0), 1});
    if (steps > 100000) return;  // far outside the view
    for (int k = 0; k <= steps; ++k)
        pixel(c0 + (c1 - c0) * k / steps, r0 + (r1 - r0) * k / steps, c);
}

void Canvas::box(double x, double y, double width, double length, double heading, Rgb c) {
    const double ch = std::cos(heading), sh = std::sin(heading);
    const double hl = 0.5 * length, hw = 0.5 * width;
    double px[4], py[4];
    const double corners[4][2] = {{hl, hw}, {hl, -hw}, {-hl, -hw}, {-hl, hw}};
    for (int k = 0; k < 4; ++k) {
        px[k] = x + corners[k][0] * ch - corners[k][1] * sh;
        py[k] = y + corners[k][0] * sh + corners[k][1] * ch;
    }
    for (int k = 0; k < 4; ++k) line(px[k], py[k], px[(k + 1) % 4], py[(k + 1) % 4], c);
    line(x, y, x + hl * ch, y + hl * sh, c);  // heading tick
}

void Canvas::circle(double x, double y, double radius_m, Rgb c) {
    const int n = std::max(12, int(radius_m * view_.px_per_m * 6));
    for (int k = 0; k < n; ++k) {
        const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
        line(x + radius_m * std::cos(a0), y + radius_m * std::sin(a0), x + radius_m * std::cos(a1),
             y + radius_m * std::sin(a1), c);
    }
}

void Canvas::grid(double step_m, Rgb c) {
    for (double x = std::ceil(view_.x_min / step_m) * step_m; x <= view_.x_max; x += step_m)
        line(x, view_.y_min, x, view_.y_max, c);
    for (double y = std::ceil(view_.y_min / step_m) * step_m; y <= view_.y_max; y += step_m)
        line(view_.x_min, y, view_.x_max, y, c);
}

void Canvas::sensor_marker(Rgb c) {
    line(-0.15, 0.15, 0.35, 0, c);
    line(-0.15, -0.15, 0.35, 0, c);
    line(-0.15, 0.15, -0.15, -0.15, c);
}

void Canvas::write_png(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot be written");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
        throw std::runtime_error(path + ": PNG encoding failed");
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, png_uint_32(w_), png_uint_32(h_), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 9);
    png_write_info(png, info);
    for (int r = 0; r < h_; ++r)
        png_write_row(png, const_cast<png_bytep>(&rgb_[size_t(r) * w_ * 3]));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fclose(f) != 0) throw std::runtime_error(path + ": write failed");
}

Rgb height_colour(double z, double z_lo, double z_hi) {
    const double u = std::clamp((z - z_lo) / std::max(1e-9, z_hi - z_lo), 0.0, 1.0);
    // blue -> cyan -> yellow -> red
    const double r = std::clamp(2.0 * u - 0.5, 0.0, 1.0), b = std::clamp(1.0 - 2.0 * u, 0.0, 1.0);
    const double g = 1.0 - std::abs(2.0 * u - 1.0) * 0.6;
    return {uint8_t(40 + 200 * r), uint8_t(40 + 170 * g), uint8_t(60 + 190 * b)};
}

Rgb id_colour(int id) {
    static const Rgb kPalette[] = {{228, 26, 28}, {55, 126, 184}, {77, 175, 74},   {152, 78, 163},
                                   {255, 127, 0}, {166, 86, 40},  {247, 129, 191}, {0, 150, 150}};
    return kPalette[(id % 8 + 8) % 8];
}

std::vector<LabelPlace> place_labels(const std::vector<LabelSpot>& spots, int width, int height,
                                     const std::vector<PixelBox>& keep_clear) {
    std::vector<LabelPlace> out;
    std::vector<PixelBox> placed;
    for (const LabelSpot& s : spots) {
        const PixelBox& o = s.object;
        auto at = [&](int col, int row) {
            // Pulled inside the picture where it would stick out (a label wider than the
            // picture keeps its left edge at 0).
            col = std::max(0, std::min(col, width - s.w));
            row = std::max(0, std::min(row, height - s.h));
            return PixelBox{col, row, col + s.w - 1, row + s.h - 1};
        };
        std::vector<PixelBox> tries = {at(o.col1 + 4, o.row0), at(o.col0 - 4 - s.w, o.row0),
                                       at(o.col0, o.row1 + 4), at(o.col0, o.row0 - 4 - s.h)};
        for (int k = 1; k <= 8; ++k)  // then stepping away from the object, down and up
            for (int sign : {1, -1}) {
                const int row = o.row0 + sign * k * (s.h / 2 + 2);
                tries.push_back(at(o.col1 + 4, row));
                tries.push_back(at(o.col0 - 4 - s.w, row));
            }
        auto clear_of = [&](const std::vector<PixelBox>& boxes, const PixelBox& t) {
            return std::none_of(boxes.begin(), boxes.end(),
                                [&](const PixelBox& p) { return p.overlaps(t); });
        };
        const PixelBox *free = nullptr, *best = nullptr;
        for (const PixelBox& t : tries) {
            if (!clear_of(placed, t)) continue;
            if (!free) free = &t;
            if (clear_of(keep_clear, t)) {
                best = &t;
                break;
            }
        }
        out.push_back({best ? *best : free ? *free : tries.front(), free != nullptr});
        if (free) placed.push_back(out.back().box);
    }
    return out;
}

std::vector<std::string> wrap_words(const std::string& text, int max_px,
                                    const std::function<int(const std::string&)>& width) {
    std::vector<std::string> lines;
    std::string line;
    size_t i = 0;
    while (i < text.size()) {
        const size_t end = std::min(text.find(' ', i), text.size());
        const std::string word = text.substr(i, end - i);
        i = end + 1;
        const std::string longer = line.empty() ? word : line + " " + word;
        if (!line.empty() && width(longer) > max_px) {
            lines.push_back(line);
            line = word;
        } else {
            line = longer;
        }
    }
    if (!line.empty() || lines.empty()) lines.push_back(line);
    return lines;
}

BevView fit_view(const std::vector<std::pair<double, double>>& points, double margin_m,
                 double min_span_m, int pixels, const BevView& fallback) {
    if (points.empty()) return fallback;
    double x0 = points[0].first, x1 = x0, y0 = points[0].second, y1 = y0;
    for (const auto& [x, y] : points) {
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    // Grown to the minimum span about the centre, then the margin on every side.
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const double sx = std::max(x1 - x0, min_span_m - 2 * margin_m) + 2 * margin_m;
    const double sy = std::max(y1 - y0, min_span_m - 2 * margin_m) + 2 * margin_m;
    BevView v;
    v.x_min = cx - 0.5 * sx, v.x_max = cx + 0.5 * sx;
    v.y_min = cy - 0.5 * sy, v.y_max = cy + 0.5 * sy;
    v.px_per_m = double(pixels) / std::max(sx, sy);
    return v;
}

}  // namespace persontrack::sim

#include "persontrack/sim/truth.h"

namespace persontrack::sim {

void draw_points(Canvas& canvas, const std::vector<float>& xyz) {
    std::vector<float> zs;
    for (size_t i = 0; i + 2 < xyz.size(); i += 3)
        if (xyz[i] != 0 || xyz[i + 1] != 0 || xyz[i + 2] != 0) zs.push_back(xyz[i + 2]);
    if (zs.empty()) return;
    const size_t k = zs.size() * 3 / 100;
    std::nth_element(zs.begin(), zs.begin() + long(k), zs.end());
    const double floor_z = zs[k];
    // Two passes so objects are drawn over the floor.
    for (int pass = 0; pass < 2; ++pass)
        for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
            const double x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
            if (x == 0 && y == 0 && z == 0) continue;
            const double above = z - floor_z;
            const bool flat = above < 0.08 || above > 2.4;  // floor and ceiling
            if (flat != (pass == 0)) continue;
            canvas.point(x, y, flat ? Rgb{215, 215, 215} : height_colour(above, 0.0, 2.0),
                         flat ? 1 : 2);
        }
}

void draw_truth(Canvas& canvas, const FrameTruth& truth) {
    for (const ObjectTruth& m : truth.movers)
        canvas.box(m.x, m.y, m.width, m.length, m.heading, {90, 90, 90});
    for (const ObjectTruth& p : truth.persons) {
        Rgb c = id_colour(p.id);
        if (!p.visible)
            c = {uint8_t(128 + c.r / 2), uint8_t(128 + c.g / 2), uint8_t(128 + c.b / 2)};
        canvas.box(p.x, p.y, std::max(p.width, 0.2), std::max(p.length, 0.2), p.heading, c);
        canvas.circle(p.x, p.y, 0.5, c);  // the eval match gate
    }
}

}  // namespace persontrack::sim
