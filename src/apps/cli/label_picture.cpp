// Label pictures: point labels, object boxes with votes, voxel outlines, truth, legend.
#include "label_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace persontrack::cli {
namespace {

using perception::DebugFrame;
using perception::DebugObject;
using perception::PointLabel;

void rect(sim::Canvas& c, double x0, double y0, double x1, double y1, sim::Rgb colour) {
    c.line(x0, y0, x1, y0, colour);
    c.line(x1, y0, x1, y1, colour);
    c.line(x1, y1, x0, y1, colour);
    c.line(x0, y1, x0, y0, colour);
}

void draw_labelled_points(sim::Canvas& c, const perception::ScanPoints& scan, const DebugFrame& d) {
    // Drawn in this order so persons lie on top of moving points, which lie on the static ones.
    const PointLabel order[] = {PointLabel::Ground, PointLabel::Background, PointLabel::Moving,
                                PointLabel::Person};
    const size_t n = std::min(d.point_labels.size(), scan.range_m.size());
    for (PointLabel want : order) {
        const bool small = want == PointLabel::Ground || want == PointLabel::Background;
        const sim::Rgb colour = want == PointLabel::Ground       ? kGroundColour
                                : want == PointLabel::Background ? kBackgroundColour
                                : want == PointLabel::Moving     ? kMovingColour
                                                                 : kPersonColour;
        for (size_t p = 0; p < n; ++p)
            if (d.point_labels[p] == want && scan.range_m[p] > 0)
                c.point(scan.x[p], scan.y[p], colour, small ? 1 : 2);
    }
}

char vote_char(int v) { return v > 0 ? '+' : (v < 0 ? '-' : '0'); }

// Which objects get text: all of them on a moving-object frame, only the persons and the ones the
// shape voter thought persons on a full scan (thousands of objects would bury the picture).
bool labelled(const DebugObject& o, size_t objects) {
    return objects <= 40 || o.person || o.votes.shape > 0;
}

void draw_objects(sim::Canvas& c, const sim::BevView& map, const DebugFrame& d,
                  const LabelPictureInfo& info, const TextPainter& text) {
    if (info.voxels)
        for (const auto& v : d.voxels) {
            const bool person = v.object >= 0 && d.objects[size_t(v.object)].person;
            rect(c, v.x - 0.5 * v.sx, v.y - 0.5 * v.sy, v.x + 0.5 * v.sx, v.y + 0.5 * v.sy,
                 person ? kPersonBox : kBackgroundBox);
        }
    for (const auto& o : d.objects)
        rect(c, o.min_x, o.min_y, o.max_x, o.max_y, o.person ? kPersonBox : kBackgroundBox);
    for (const auto& o : d.objects) {
        if (!labelled(o, d.objects.size())) continue;
        int col, row;
        if (!map.to_pixel(o.max_x, o.min_y, col, row)) continue;  // top right corner of the box
        char line1[64], line2[64], line3[64];
        if (o.track_id > 0)
            std::snprintf(line1, sizeof line1, "%s  track %d", o.person ? "PERSON" : "background",
                          o.track_id);
        else
            std::snprintf(line1, sizeof line1, "%s", o.person ? "PERSON" : "background");
        std::snprintf(line2, sizeof line2, "shape%c normals%c shadow%c", vote_char(o.votes.shape),
                      vote_char(o.votes.normals), vote_char(o.votes.shadow));
        std::snprintf(line3, sizeof line3, "h %.2f w %.2f l %.2f m, %d pts", o.height, o.width,
                      o.length, o.points);
        const sim::Rgb ink = o.person ? kPersonBox : sim::Rgb{40, 40, 40};
        const int lh = text.line_height();
        text.draw(c, col + 4, row + lh - 4, line1, ink);
        text.draw(c, col + 4, row + 2 * lh - 4, line2, {40, 40, 40});
        text.draw(c, col + 4, row + 3 * lh - 4, line3, {40, 40, 40});
    }
}

void draw_grey_truth(sim::Canvas& c, const sim::FrameTruth& t) {
    for (const auto& p : t.persons) {
        if (!p.visible) continue;
        c.box(p.x, p.y, std::max(p.width, 0.2), std::max(p.length, 0.2), p.heading, kTruthColour);
        c.circle(p.x, p.y, 0.5, kTruthColour);
    }
}

constexpr int kLegendLines = 5;

void swatch(sim::Canvas& c, int col, int row, sim::Rgb colour) {
    for (int r = row - 9; r <= row; ++r)
        for (int k = col; k < col + 10; ++k) c.pixel(k, r, colour);
}

void draw_legend(sim::Canvas& c, int top, const LabelPictureInfo& info, const TextPainter& text) {
    for (int r = top; r < c.height(); ++r)
        for (int k = 0; k < c.width(); ++k) c.pixel(k, r, {255, 255, 255});
    for (int k = 0; k < c.width(); ++k) c.pixel(k, top, {120, 120, 120});
    const int lh = text.line_height();
    int row = top + lh + 2, col = 6;
    text.draw(c, col, row, info.title, {0, 0, 0});
    row += lh;
    struct Entry {
        sim::Rgb colour;
        const char* what;
    };
    const Entry points[] = {{kBackgroundColour, "static (background model)"},
                            {kMovingColour, "moving"},
                            {kPersonColour, "person"},
                            {kGroundColour, "ground"}};
    for (const auto& e : points) {
        swatch(c, col, row, e.colour);
        col += 14 + text.draw(c, col + 14, row, e.what, {0, 0, 0}) + 12;
    }
    row += lh;
    col = 6;
    swatch(c, col, row, kPersonBox);
    col += 14 + text.draw(c, col + 14, row, "person object", {0, 0, 0}) + 12;
    swatch(c, col, row, kBackgroundBox);
    col += 14 +
           text.draw(c, col + 14, row, info.voxels ? "other object (and voxels)" : "other object",
                     {0, 0, 0}) +
           12;
    swatch(c, col, row, kTruthColour);
    text.draw(c, col + 14, row, "truth, 0.5 m match circle", {0, 0, 0});
    row += lh;
    text.draw(c, 6, row, "votes: + person, - background, 0 abstains; person iff more + than -",
              {0, 0, 0});
}

}  // namespace

int legend_rows(const TextPainter& text) { return (kLegendLines + 1) * text.line_height(); }

void draw_label_picture(sim::Canvas& canvas, const sim::BevView& map,
                        const perception::ScanPoints& scan, const DebugFrame& debug,
                        const LabelPictureInfo& info, const TextPainter& text) {
    canvas.grid(1.0, {238, 238, 238});
    draw_labelled_points(canvas, scan, debug);
    if (info.truth) draw_grey_truth(canvas, *info.truth);
    draw_objects(canvas, map, debug, info, text);
    canvas.sensor_marker({0, 0, 0});
    draw_legend(canvas, map.height(), info, text);
}

}  // namespace persontrack::cli
