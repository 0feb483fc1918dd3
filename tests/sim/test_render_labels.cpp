// `persontrack render --labels` as a user runs it on a simulated scenario: the PNG is written and
// the points it colours as person lie on the simulator's truth person; bad arguments exit 64.
#include <png.h>
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "persontrack/exit_codes.h"
#include "persontrack/sim/render.h"
#include "persontrack/sim/simulator.h"
#include "sim_support.h"

using namespace persontrack;

namespace {

struct Run {
    int code = -1;
    std::string out, err;
};

std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

Run run(const std::string& args, const std::filesystem::path& dir) {
    const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
    const int st = std::system(
        (pt_test::persontrack_bin() + " " + args + " >" + out.string() + " 2>" + err.string())
            .c_str());
    Run r;
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

struct Image {
    int w = 0, h = 0;
    std::vector<uint8_t> rgb;
    bool is(int col, int row, int r, int g, int b) const {
        const uint8_t* p = &rgb[(size_t(row) * w + col) * 3];
        return p[0] == r && p[1] == g && p[2] == b;
    }
};

Image read_png(const std::string& path) {
    Image img;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    REQUIRE(f);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
    img.w = int(png_get_image_width(png, info));
    img.h = int(png_get_image_height(png, info));
    REQUIRE(png_get_color_type(png, info) == PNG_COLOR_TYPE_RGB);
    png_bytepp rows = png_get_rows(png, info);
    img.rgb.resize(size_t(img.w) * img.h * 3);
    for (int r = 0; r < img.h; ++r)
        std::copy(rows[r], rows[r] + img.w * 3, img.rgb.begin() + long(r) * img.w * 3);
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return img;
}

}  // namespace

TEST_CASE("render --labels colours as person only the points on the truth person",
          "[sim][cli][render]") {
    // baseline frame 60: one person walking, the model long ready. The person colour
    // (kPersonColour of src/apps/cli/label_picture.h) must appear, and only within the 0.5 m
    // match radius (plus the 2-pixel point size) of where the simulator put the person.
    const auto dir = pt_test::scratch_dir("render-labels");
    const std::string png = (dir / "labels.png").string();
    const int frame = 60;
    const Run r = run("render --labels " + pt_test::scenario_path("baseline") + " --frame " +
                          std::to_string(frame) + " --extent -1 13 -7 7 --px-per-m 40 --out " + png,
                      dir);
    INFO(r.err);
    REQUIRE(r.code == kExitOk);
    CHECK(r.out.find("1 persons") != std::string::npos);
    const Image img = read_png(png);
    REQUIRE(img.w == 560);
    REQUIRE(img.h > 560);  // the map, then the legend strip below it

    sim::Simulator simulator(pt_test::scenario("baseline"), 1);
    sim::SimFrame f;
    simulator.frame(frame, f);
    REQUIRE(f.truth.persons.size() == 1);
    const auto& truth = f.truth.persons[0];
    REQUIRE(truth.visible);
    sim::BevView view;  // the same extent and scale as the command line above
    int tc, tr;
    REQUIRE(view.to_pixel(truth.x, truth.y, tc, tr));

    int person = 0, far_from_truth = 0, moving = 0, background = 0;
    for (int row = 0; row < 560; ++row)  // the map only: the legend has its own swatches
        for (int col = 0; col < img.w; ++col) {
            if (img.is(col, row, 160, 32, 240)) {
                ++person;
                far_from_truth += std::hypot(col - tc, row - tr) > 0.5 * 40 + 2;
            }
            moving += img.is(col, row, 40, 170, 60);
            background += img.is(col, row, 225, 110, 110);
        }
    CHECK(person >= 40);
    CHECK(far_from_truth == 0);
    CHECK(background > 1000);  // the office's walls and floor, static in the model
    (void)moving;              // moving but unclassified points are allowed, not required
}

TEST_CASE(
    "render --labels on the first scan shows the model as created, and --voxels outlines voxels",
    "[sim][cli][render]") {
    // Frame 0 of standing-start: everything static but the standing person, whom the full-scan
    // classification already calls a person (4.2.1). --voxels adds red outlines of the person's
    // voxels (drawn over its points), so the picture gains red pixels.
    const auto dir = pt_test::scratch_dir("render-labels-0");
    struct Counts {
        int person = 0, moving = 0, red = 0;
    };
    auto render = [&](const std::string& extra) {
        const std::string png = (dir / "first.png").string();
        const Run r =
            run("render --labels " + pt_test::scenario_path("standing-start") +
                    " --frame 0 --extent 2 7 -3 2 --px-per-m 80" + extra + " --out " + png,
                dir);
        INFO(r.err);
        REQUIRE(r.code == kExitOk);
        CHECK(r.out.find("model created") != std::string::npos);
        const Image img = read_png(png);
        Counts c;
        for (int row = 0; row < 400; ++row)  // the 5 m x 5 m map at 80 px/m
            for (int col = 0; col < img.w; ++col) {
                c.person += img.is(col, row, 160, 32, 240);
                c.moving += img.is(col, row, 40, 170, 60);
                c.red += img.is(col, row, 220, 20, 20);
            }
        return c;
    };
    const Counts plain = render("");
    CHECK(plain.person >= 40);
    CHECK(plain.moving == 0);  // nothing is "moving" on the scan the model is made from
    const Counts voxels = render(" --voxels");
    CHECK(voxels.red > plain.red + 20);
}

TEST_CASE("render --labels rejects bad arguments with exit 64 and one line", "[sim][cli][render]") {
    const auto dir = pt_test::scratch_dir("render-labels-bad");
    const std::string scen = pt_test::scenario_path("baseline");
    const std::string out = " --out " + (dir / "x.png").string();
    const char* cases[] = {
        " --voxels",                 // --voxels needs --labels
        " --preset paper",           // so does --preset
        " --labels --trail",         // a truth trail is not drawn on a label picture
        " --labels --preset nope",   // unknown preset
        " --labels --frame 100000",  // beyond any frame_id
        " --labels --frame 5000",    // past the scenario's last frame
    };
    for (const char* c : cases) {
        const Run r = run("render " + scen + c + out, dir);
        INFO(c << ": " << r.err);
        CHECK(r.code == kExitUsage);
        CHECK(!r.err.empty());
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') <= 2);  // CLI11 adds a --help hint
    }
}

TEST_CASE("render --labels keeps its caption inside a narrow picture", "[sim][cli][render]") {
    // Proves issue 20 item 9: the caption and legend were drawn on one line each and cut at the
    // right edge of a picture narrower than the text. Now they wrap: no ink in the last columns.
    const auto dir = pt_test::scratch_dir("render-labels-narrow");
    const std::string png = (dir / "narrow.png").string();
    const Run r = run("render --labels " + pt_test::scenario_path("standing-start") +
                          " --frame 0 --extent 2 7 -2 2 --px-per-m 60 --out " + png,
                      dir);
    INFO(r.err);
    REQUIRE(r.code == kExitOk);
    const Image img = read_png(png);
    REQUIRE(img.w == 240);
    const int map_rows = 5 * 60;
    REQUIRE(img.h > map_rows + 60);  // the caption took several lines
    int ink_at_edge = 0, ink = 0;
    for (int row = map_rows + 1; row < img.h; ++row)
        for (int col = 0; col < img.w; ++col) {
            const uint8_t* p = &img.rgb[(size_t(row) * img.w + col) * 3];
            const bool dark = p[0] < 160 && p[1] < 160 && p[2] < 160;
            ink += dark;
            ink_at_edge += dark && col >= img.w - 3;
        }
    CHECK(ink > 500);  // the text is there
    CHECK(ink_at_edge == 0);
}

TEST_CASE("render --labels counts the tracks its labels show, tentative ones too",
          "[sim][cli][render]") {
    // Proves issue 20 item 9: the caption said "0 tracks" while a box said "track 1" (tentative
    // on the first scan). The caption's count and stdout's labelled objects now agree.
    const auto dir = pt_test::scratch_dir("render-labels-tracks");
    const Run r = run("render --labels " + pt_test::scenario_path("standing-start") +
                          " --frame 0 --out " + (dir / "t.png").string(),
                      dir);
    INFO(r.out << r.err);
    REQUIRE(r.code == kExitOk);
    std::istringstream lines(r.out);
    std::string caption, line;
    std::getline(lines, caption);
    std::set<int> ids, tentative;
    while (std::getline(lines, line)) {
        const auto at = line.find("track ");
        if (at == std::string::npos) continue;
        const int id = std::stoi(line.substr(at + 6));
        ids.insert(id);
        if (line.find("(tentative)") != std::string::npos) tentative.insert(id);
    }
    REQUIRE(!ids.empty());
    const auto n_at = caption.find(" track");
    REQUIRE(n_at != std::string::npos);
    const int counted = std::stoi(caption.substr(caption.rfind(", ", n_at) + 2));
    CHECK(counted >= int(ids.size()));
    CHECK_THAT(caption, Catch::Contains(std::to_string(tentative.size()) + " tentative)"));
}

TEST_CASE("render's default view makes a person large, and the plain picture has a legend",
          "[sim][cli][render]") {
    // Proves issue 20 item 9: at the old default (40 px/m over 14 m) a person was about 20 px.
    // The default now frames the persons: the 0.5 m match circle spans 100 px or more. And the
    // plain picture gained a legend: its height-ramp swatches are solid 10 x 10 squares.
    const auto dir = pt_test::scratch_dir("render-default");
    const std::string png = (dir / "l.png").string();
    Run r = run(
        "render --labels " + pt_test::scenario_path("baseline") + " --frame 60 --out " + png, dir);
    INFO(r.err);
    REQUIRE(r.code == kExitOk);
    Image img = read_png(png);
    int c0 = img.w, c1 = -1;
    for (int row = 0; row < img.w; ++row)  // the square map, not the legend's grey swatch
        for (int col = 0; col < img.w; ++col)
            if (img.is(col, row, 90, 90, 90)) c0 = std::min(c0, col), c1 = std::max(c1, col);
    CHECK(c1 - c0 >= 100);

    r = run("render " + pt_test::scenario_path("baseline") + " --frame 60 --out " + png, dir);
    REQUIRE(r.code == kExitOk);
    img = read_png(png);
    REQUIRE(img.h > img.w + 30);  // the square map of the persons' area, then the legend strip
    const sim::Rgb top = sim::height_colour(1.9, 0, 2);
    bool square = false;
    for (int row = img.w + 9; row < img.h && !square; ++row)
        for (int col = 0; col + 10 <= img.w && !square; ++col) {
            bool all = true;
            for (int dr = 0; dr < 10 && all; ++dr)
                for (int dc = 0; dc < 10 && all; ++dc)
                    all = img.is(col + dc, row - dr, top.r, top.g, top.b);
            square = all;
        }
    CHECK(square);
}
