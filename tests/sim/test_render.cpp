// The bird's-eye canvas puts sensor-frame metres where the picture says and writes a PNG that
// libpng reads back.
#include <png.h>

#include <catch2/catch.hpp>
#include <cstdio>

#include "persontrack/sim/render.h"
#include "persontrack/sim/truth.h"
#include "support/paths.h"

using namespace persontrack::sim;

TEST_CASE("bird's-eye view maps x up and y left", "[sim][render]") {
    BevView v;  // x -1..13, y -7..7, 40 px/m
    CHECK(v.width() == 560);
    CHECK(v.height() == 560);
    int c, r;
    REQUIRE(v.to_pixel(0, 0, c, r));
    CHECK(c == 280);
    CHECK(r == 520);
    REQUIRE(v.to_pixel(10, 5, c, r));  // ahead and to the left: up and left in the picture
    CHECK(c == 80);
    CHECK(r == 120);
    CHECK_FALSE(v.to_pixel(20, 0, c, r));
}

TEST_CASE("canvas draws and round-trips through PNG", "[sim][render]") {
    BevView v;
    v.x_min = 0;
    v.x_max = 4;
    v.y_min = -2;
    v.y_max = 2;
    v.px_per_m = 10;
    Canvas canvas(v);
    canvas.point(1.0, 0.0, {255, 0, 0}, 1);
    FrameTruth t;
    ObjectTruth p;
    p.id = 1;
    p.x = 3;
    p.y = 0;
    p.width = 1.0;
    p.length = 1.0;
    p.visible = true;
    t.persons.push_back(p);
    draw_truth(canvas, t);
    const auto path = (pt_test::scratch_dir("sim-render") / "c.png").string();
    canvas.write_png(path);

    std::FILE* f = std::fopen(path.c_str(), "rb");
    REQUIRE(f);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
    CHECK(png_get_image_width(png, info) == 40);
    CHECK(png_get_image_height(png, info) == 40);
    png_bytepp rows = png_get_rows(png, info);
    // The red point at x=1, y=0 -> column 20, row 30.
    CHECK(int(rows[30][20 * 3]) == 255);
    CHECK(int(rows[30][20 * 3 + 1]) == 0);
    // Box edge (x = 3.5, front side) is drawn in person 1's colour at row 5; inside is white.
    const Rgb c = id_colour(1);
    CHECK(int(rows[5][20 * 3]) == c.r);
    CHECK(int(rows[12][22 * 3]) == 255);
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
}

TEST_CASE("writing a PNG where it cannot go names the file", "[sim][render]") {
    Canvas canvas(BevView{});
    CHECK_THROWS_WITH(canvas.write_png("/nonexistent/dir/x.png"),
                      Catch::Contains("/nonexistent/dir/x.png"));
}

TEST_CASE("labels of two persons 0.6 m apart do not overlap and stay inside the picture",
          "[sim][render]") {
    // Proves issue 20 item 9: each label was drawn at its box's top-right corner, so two persons
    // 0.6 m apart (24 px at 40 px/m) got labels on top of each other, cut at the image edge.
    BevView v;  // 560 x 560 px
    auto box_at = [&](double x, double y) {
        PixelBox b;
        v.to_pixel(x + 0.25, y + 0.25, b.col0, b.row0);
        v.to_pixel(x - 0.25, y - 0.25, b.col1, b.row1);
        return b;
    };
    for (const double y : {0.0, -6.5}) {  // in the middle, and at the right edge of the view
        const PixelBox a = box_at(6.0, y), b = box_at(6.0, y + 0.6);
        const std::vector<LabelSpot> spots = {{a, 190, 47}, {b, 190, 47}};
        const std::vector<LabelPlace> at = place_labels(spots, v.width(), v.height(), {a, b});
        REQUIRE(at.size() == 2);
        INFO("y " << y);
        CHECK(at[0].free);
        CHECK(at[1].free);
        CHECK_FALSE(at[0].box.overlaps(at[1].box));
        for (const auto& p : at) {
            CHECK(p.box.inside(v.width(), v.height()));
            CHECK_FALSE(p.box.overlaps(a));  // text never hides a person
            CHECK_FALSE(p.box.overlaps(b));
            CHECK(p.box.col1 - p.box.col0 + 1 == 190);
        }
    }
}

TEST_CASE("wrap_words keeps every line within the width", "[sim][render]") {
    const auto width = [](const std::string& s) { return int(s.size()) * 7; };  // 7 px a char
    const std::string caption =
        "frame_id 0 (scan 0): first scan, full classification (model created), 0 moving "
        "points, 12 objects, 1 persons, 1 track (0 confirmed, 0 coasting, 1 tentative)";
    const auto lines = wrap_words(caption, 300, width);
    CHECK(lines.size() >= 4);
    std::string joined;
    for (const auto& l : lines) {
        CHECK(width(l) <= 300);
        joined += (joined.empty() ? "" : " ") + l;
    }
    CHECK(joined == caption);  // nothing lost
}

TEST_CASE("fit_view frames the persons so one is tens of pixels across", "[sim][render]") {
    const BevView fallback;
    const BevView v = fit_view({{8.3, -0.9}, {7.9, -0.3}}, 2.5, 7.0, 840, fallback);
    int c, r;
    CHECK(v.to_pixel(8.3, -0.9, c, r));
    CHECK(v.to_pixel(7.9, -0.3, c, r));
    CHECK(v.width() <= 842);
    CHECK(0.5 * v.px_per_m >= 50);  // a 0.5 m wide person: at least 50 px (was 20)
    const BevView none = fit_view({}, 2.5, 7.0, 840, fallback);
    CHECK(none.px_per_m == fallback.px_per_m);
}
