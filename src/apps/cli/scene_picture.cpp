// The plain bird's-eye picture and its legend.
#include "scene_picture.h"

#include "bev_text.h"
#include "legend.h"

namespace persontrack::cli {

sim::BevView view_around(const std::vector<std::pair<double, double>>& persons) {
    sim::BevView room;  // the whole default area when nobody is known
    room.px_per_m = 60;
    // 2.5 m around the persons, at least 7 m a side, 840 px: a 0.5 m person is 60 px or more.
    return sim::fit_view(persons, 2.5, 7.0, 840, room);
}

namespace {

Legend scene_legend(const ScenePicture& p) {
    Legend lg;
    lg.caption = p.caption;
    lg.groups.push_back({{sim::height_colour(0.1, 0, 2), "0.1 m"},
                         {sim::height_colour(0.7, 0, 2), "0.7 m"},
                         {sim::height_colour(1.3, 0, 2), "1.3 m"},
                         {sim::height_colour(1.9, 0, 2), "1.9 m above the floor"},
                         {{215, 215, 215}, "floor and ceiling"}});
    std::vector<LegendEntry> boxes;
    if (p.truth)
        for (const auto& person : p.truth->persons)
            boxes.push_back(
                {sim::id_colour(person.id), "truth person " + std::to_string(person.id) +
                                                (person.visible ? "" : " (hidden: pale)")});
    if (p.truth && !p.truth->movers.empty()) boxes.push_back({{90, 90, 90}, "truth mover"});
    if (!boxes.empty()) lg.groups.push_back(boxes);
    lg.notes.push_back(std::string("x ahead (up), y left; 1 m grid; the sensor is the black "
                                   "triangle") +
                       (p.truth ? "; circles: the 0.5 m match gate of `persontrack eval`" : "") +
                       (p.trail ? "; dots: every truth position of the run" : ""));
    return lg;
}

}  // namespace

void write_scene_picture(const ScenePicture& p, const sim::BevView& view, const std::string& out) {
    TextPainter text(12);
    const Legend lg = scene_legend(p);
    sim::BevView with_legend = view;
    with_legend.x_min -= legend_height(lg, view.width(), text) / view.px_per_m;
    sim::Canvas canvas(with_legend);
    canvas.grid(1.0, {238, 238, 238});
    if (p.xyz) sim::draw_points(canvas, *p.xyz);
    if (p.trail)
        for (const auto& t : *p.trail)
            for (const auto& person : t.persons)
                if (person.visible) canvas.point(person.x, person.y, sim::id_colour(person.id), 1);
    if (p.truth) sim::draw_truth(canvas, *p.truth);
    canvas.sensor_marker({0, 0, 0});
    draw_legend(canvas, view.height(), lg, text);
    canvas.write_png(out);
}

}  // namespace persontrack::cli
