// Label pictures: point labels, object boxes with votes, voxel outlines, truth, legend.
#include "label_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "legend.h"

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

// The object's box in pixels (x_max is the top row, y_max the left column).
sim::PixelBox pixel_box(const sim::BevView& map, const DebugObject& o) {
    sim::PixelBox b;
    map.to_pixel(o.max_x, o.max_y, b.col0, b.row0);
    map.to_pixel(o.min_x, o.min_y, b.col1, b.row1);
    return b;
}

struct Label {
    const DebugObject* object;
    std::string lines[3];
};

std::vector<Label> label_texts(const perception::FrameResult& r) {
    std::vector<Label> out;
    const auto& objects = r.debug.objects;
    for (const auto& o : objects) {
        if (!labelled(o, objects.size())) continue;
        Label l{&o, {}};
        const std::string track = track_text(r, o.track_id);
        l.lines[0] =
            std::string(o.person ? "PERSON" : "background") + (track.empty() ? "" : "  " + track);
        char buf[96];
        std::snprintf(buf, sizeof buf, "shape%c normals%c shadow%c", vote_char(o.votes.shape),
                      vote_char(o.votes.normals), vote_char(o.votes.shadow));
        l.lines[1] = buf;
        std::snprintf(buf, sizeof buf, "h %.2f w %.2f l %.2f m, %d pts", o.height, o.width,
                      o.length, o.points);
        l.lines[2] = buf;
        out.push_back(std::move(l));
    }
    return out;
}

// A label's text on a pale backing, so it reads over points and grid; a leader line joins it to
// its object when the label had to move away from the box.
void draw_label(sim::Canvas& c, const Label& l, const sim::PixelBox& at, const sim::PixelBox& box,
                const TextPainter& text) {
    for (int r = at.row0; r <= at.row1; ++r)
        for (int k = at.col0; k <= at.col1; ++k) {
            if (k < 0 || r < 0 || k >= c.width() || r >= c.height()) continue;
            const uint8_t* p = &c.rgb()[(size_t(r) * c.width() + k) * 3];
            auto pale = [](uint8_t v) { return uint8_t(255 - (255 - v) / 4); };
            c.pixel(k, r, {pale(p[0]), pale(p[1]), pale(p[2])});
        }
    const bool near = at.col0 <= box.col1 + 8 && box.col0 <= at.col1 + 8 &&
                      at.row0 <= box.row1 + 8 && box.row0 <= at.row1 + 8;
    const sim::Rgb ink = l.object->person ? kPersonBox : sim::Rgb{40, 40, 40};
    if (!near) {  // from the label's edge nearest the box to the box's top corner
        const int from_col = at.col0 > box.col1 ? at.col0 : at.col1;
        const int to_col = at.col0 > box.col1 ? box.col1 : box.col0;
        const int steps = std::max({std::abs(to_col - from_col), std::abs(box.row0 - at.row0), 1});
        for (int k = 0; k <= steps; ++k)
            c.pixel(from_col + (to_col - from_col) * k / steps,
                    at.row0 + (box.row0 - at.row0) * k / steps, ink);
    }
    const int lh = text.line_height();
    text.draw(c, at.col0 + 2, at.row0 + lh - 3, l.lines[0], ink);
    text.draw(c, at.col0 + 2, at.row0 + 2 * lh - 3, l.lines[1], {40, 40, 40});
    text.draw(c, at.col0 + 2, at.row0 + 3 * lh - 3, l.lines[2], {40, 40, 40});
}

void draw_objects(sim::Canvas& c, const sim::BevView& map, const perception::FrameResult& r,
                  const LabelPictureInfo& info, const TextPainter& text) {
    const DebugFrame& d = r.debug;
    if (info.voxels)
        for (const auto& v : d.voxels) {
            const bool person = v.object >= 0 && d.objects[size_t(v.object)].person;
            rect(c, v.x - 0.5 * v.sx, v.y - 0.5 * v.sy, v.x + 0.5 * v.sx, v.y + 0.5 * v.sy,
                 person ? kPersonBox : kBackgroundBox);
        }
    for (const auto& o : d.objects)
        rect(c, o.min_x, o.min_y, o.max_x, o.max_y, o.person ? kPersonBox : kBackgroundBox);
    // Persons first, so theirs are the labels that get the places next to their boxes.
    std::vector<Label> labels = label_texts(r);
    std::stable_partition(labels.begin(), labels.end(),
                          [](const Label& l) { return l.object->person; });
    // Objects outside the map get no label (it would be pulled in, far from its box).
    const sim::PixelBox whole{0, 0, map.width() - 1, map.height() - 1};
    labels.erase(
        std::remove_if(labels.begin(), labels.end(),
                       [&](const Label& l) { return !pixel_box(map, *l.object).overlaps(whole); }),
        labels.end());
    std::vector<sim::LabelSpot> spots;
    for (const auto& l : labels) {
        const int w =
            4 + std::max({text.width(l.lines[0]), text.width(l.lines[1]), text.width(l.lines[2])});
        spots.push_back({pixel_box(map, *l.object), w, 3 * text.line_height() + 2});
    }
    std::vector<sim::PixelBox> persons;
    for (const auto& o : d.objects)
        if (o.person) persons.push_back(pixel_box(map, o));
    const std::vector<sim::LabelPlace> at =
        sim::place_labels(spots, map.width(), map.height(), persons);
    // A person's label is always drawn; another object's only where it has room of its own.
    for (size_t i = 0; i < labels.size(); ++i)
        if (at[i].free || labels[i].object->person)
            draw_label(c, labels[i], at[i].box, spots[i].object, text);
}

void draw_grey_truth(sim::Canvas& c, const sim::FrameTruth& t) {
    for (const auto& p : t.persons) {
        if (!p.visible) continue;
        c.box(p.x, p.y, std::max(p.width, 0.2), std::max(p.length, 0.2), p.heading, kTruthColour);
        c.circle(p.x, p.y, 0.5, kTruthColour);
    }
}

Legend label_legend(const LabelPictureInfo& info) {
    Legend lg;
    lg.caption = info.title;
    lg.groups.push_back({{kBackgroundColour, "static (background model)"},
                         {kMovingColour, "moving"},
                         {kPersonColour, "person"},
                         {kGroundColour, "ground"}});
    lg.groups.push_back(
        {{kPersonBox, "person object"},
         {kBackgroundBox, info.voxels ? "other object (and voxels)" : "other object"},
         {kTruthColour, "truth, 0.5 m match circle"}});
    lg.notes.push_back("votes: + person, - background, 0 abstains; person iff more + than -");
    return lg;
}

}  // namespace

std::string track_text(const perception::FrameResult& r, int track_id) {
    if (track_id <= 0) return {};
    const char* state = "tentative";  // a track the tracker holds but does not report yet
    for (const auto& t : r.tracks)
        if (int(t.id) == track_id) state = perception::to_string(t.state);
    return "track " + std::to_string(track_id) + " (" + state + ")";
}

std::string tracks_summary(const perception::FrameResult& r) {
    int confirmed = 0, coasting = 0;
    for (const auto& t : r.tracks)
        (t.state == perception::TrackState::Coasting ? coasting : confirmed) += 1;
    // Tentative tracks the labels show, whether or not the tracker listed them.
    std::vector<int> tentative;
    for (const auto& t : r.tentative) tentative.push_back(int(t.id));
    for (const auto& o : r.debug.objects)
        if (o.track_id > 0 && track_text(r, o.track_id).find("tentative") != std::string::npos &&
            std::find(tentative.begin(), tentative.end(), o.track_id) == tentative.end())
            tentative.push_back(o.track_id);
    const size_t all = r.tracks.size() + tentative.size();
    return std::to_string(all) + (all == 1 ? " track (" : " tracks (") + std::to_string(confirmed) +
           " confirmed, " + std::to_string(coasting) + " coasting, " +
           std::to_string(tentative.size()) + " tentative)";
}

bool labelled(const DebugObject& o, size_t objects) {
    return objects <= 40 || o.person || o.votes.shape > 0;
}

void write_label_picture(const sim::BevView& map, const perception::ScanPoints& scan,
                         const perception::FrameResult& r, const LabelPictureInfo& info,
                         const std::string& out) {
    TextPainter text(12);
    if (!text.ok())
        std::fprintf(stderr, "persontrack render: warning: no text on the picture: %s\n",
                     text.error().c_str());
    const Legend lg = label_legend(info);
    sim::BevView with_legend = map;
    with_legend.x_min -= legend_height(lg, map.width(), text) / map.px_per_m;
    sim::Canvas canvas(with_legend);
    canvas.grid(1.0, {238, 238, 238});
    draw_labelled_points(canvas, scan, r.debug);
    if (info.truth) draw_grey_truth(canvas, *info.truth);
    draw_objects(canvas, map, r, info, text);
    canvas.sensor_marker({0, 0, 0});
    draw_legend(canvas, map.height(), lg, text);
    canvas.write_png(out);
}

}  // namespace persontrack::cli
