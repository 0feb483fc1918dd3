// Bird's-eye pictures (PNG via libpng): a small drawing API in sensor-frame metres, so other
// tools (e.g. perception debug labels) can colour points and boxes their own way.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace persontrack::sim {

struct Rgb {
    uint8_t r = 0, g = 0, b = 0;
};

// Maps sensor-frame (x forward, y left) to pixels: x grows up the image, y grows to the left.
struct BevView {
    double x_min = -1, x_max = 13;  // metres shown along x
    double y_min = -7, y_max = 7;   // metres shown along y
    double px_per_m = 40;
    int width() const;
    int height() const;
    bool to_pixel(double x, double y, int& col, int& row) const;  // false when outside
};

class Canvas {
public:
    Canvas(const BevView& view, Rgb background = {255, 255, 255});
    const BevView& view() const { return view_; }
    int width() const { return w_; }
    int height() const { return h_; }

    void pixel(int col, int row, Rgb c);                  // clipped
    void point(double x, double y, Rgb c, int size = 1);  // size x size pixels
    void line(double x0, double y0, double x1, double y1, Rgb c);
    // Rectangle of width (across heading) and length (along heading) centred at (x, y).
    void box(double x, double y, double width, double length, double heading, Rgb c);
    void circle(double x, double y, double radius_m, Rgb c);
    void grid(double step_m, Rgb c);  // lines every step metres
    void sensor_marker(Rgb c);        // arrow at the origin pointing +x

    // Throws std::runtime_error naming the file when it cannot be written.
    void write_png(const std::string& path) const;
    const std::vector<uint8_t>& rgb() const { return rgb_; }

private:
    BevView view_;
    int w_, h_;
    std::vector<uint8_t> rgb_;
};

struct FrameTruth;

// Scan points (3 floats per point, sensor frame; (0,0,0) = no return) coloured by height above
// the floor; the floor is taken as the 3rd percentile of z and drawn light grey.
void draw_points(Canvas& canvas, const std::vector<float>& xyz);
// Truth boxes: persons in their id colour (dimmed when not visible), movers in grey.
void draw_truth(Canvas& canvas, const FrameTruth& truth);

// Height colour ramp for points: blue (low) .. red (high) over [z_lo, z_hi].
Rgb height_colour(double z, double z_lo, double z_hi);
// A distinct colour per object id (truth boxes, labels).
Rgb id_colour(int id);

// A rectangle of pixels, corners inclusive.
struct PixelBox {
    int col0 = 0, row0 = 0, col1 = 0, row1 = 0;
    bool overlaps(const PixelBox& o) const {
        return col0 <= o.col1 && o.col0 <= col1 && row0 <= o.row1 && o.row0 <= row1;
    }
    bool inside(int width, int height) const {
        return col0 >= 0 && row0 >= 0 && col1 < width && row1 < height;
    }
};

// A text label of w x h pixels that belongs to the object drawn in `object`.
struct LabelSpot {
    PixelBox object;
    int w = 0, h = 0;
};

// Where each label goes (same order): beside its object (right, left, below, above, then
// further along), inside the width x height picture, overlapping no label placed before it and,
// where it can, none of the `keep_clear` boxes (e.g. the persons, so text never hides them); a
// label that finds no free place gets its first place that fits the picture and free = false.
struct LabelPlace {
    PixelBox box;
    bool free = true;  // overlaps no label placed before it
};
std::vector<LabelPlace> place_labels(const std::vector<LabelSpot>& spots, int width, int height,
                                     const std::vector<PixelBox>& keep_clear = {});

// Splits text at spaces into lines no wider than max_px as `width` measures them (a single
// word wider than that gets a line of its own).
std::vector<std::string> wrap_words(const std::string& text, int max_px,
                                    const std::function<int(const std::string&)>& width);

// The view that frames the given points (x, y pairs, sensor frame) with `margin_m` around them,
// at least min_span_m a side, about `pixels` pixels on the longer side; `fallback` without points.
BevView fit_view(const std::vector<std::pair<double, double>>& points, double margin_m,
                 double min_span_m, int pixels, const BevView& fallback);

}  // namespace persontrack::sim
