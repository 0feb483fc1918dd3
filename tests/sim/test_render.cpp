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
