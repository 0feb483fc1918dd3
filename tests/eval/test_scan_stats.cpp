// The realism statistics (eval/scan_stats.h) on constructed scans whose answer is known: each
// case builds images where a measure must come out at a counted value, and fails if the
// statistic miscounts, misplaces or ignores it.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "persontrack/eval/scan_stats.h"

using namespace persontrack;

namespace {

constexpr int kW = 2048, kH = 32;

// A sphere of constant range round the sensor (0.18 deg columns, 0.35 deg rows): locally flat to
// < 0.5 mm at 5 m over a 5x5 window, so a plane fit measures the added noise only.
eval::ScanImages sphere(float range_m, uint16_t refl = 40) {
    eval::ScanImages s;
    s.w = kW;
    s.h = kH;
    const size_t n = size_t(kW) * kH;
    s.range_m.assign(n, range_m);
    s.signal.assign(n, 200);
    s.reflectivity.assign(n, refl);
    s.near_ir.assign(n, 500);
    s.measured.assign(n, 1);
    s.xyz.assign(3 * n, 0.0f);
    s.has_signal = s.has_near_ir = true;
    return s;
}

// xyz from the ranges (call after editing range_m).
void place(eval::ScanImages& s) {
    for (int r = 0; r < s.h; ++r)
        for (int c = 0; c < s.w; ++c) {
            const size_t i = size_t(r) * size_t(s.w) + size_t(c);
            const double az = 2 * M_PI * c / s.w, el = (16 - r) * 0.35 * M_PI / 180;
            const double rr = s.range_m[i];
            s.xyz[3 * i] = float(rr * std::cos(el) * std::cos(az));
            s.xyz[3 * i + 1] = float(rr * std::cos(el) * std::sin(az));
            s.xyz[3 * i + 2] = float(rr * std::sin(el));
        }
}

float& at(eval::ScanImages& s, int r, int c) {
    return s.range_m[size_t(r) * size_t(s.w) + size_t(c)];
}

eval::ScanStats stats_of(const eval::ScanImages& s) {
    eval::ScanStatsAccumulator acc;
    eval::accumulate(s, acc);
    return eval::finish(acc);
}

double row_value(const eval::ScanStats& s, const std::string& key) {
    for (const auto& r : eval::stat_rows(s))
        if (r.key == key) return r.value;
    FAIL("no row " << key);
    return 0;
}

}  // namespace

TEST_CASE("scan stats: small no-return clusters are counted, large ones are not", "[scan_stats]") {
    auto s = sphere(5.0f);
    for (int r = 10; r < 13; ++r)
        for (int c = 100; c < 103; ++c) at(s, r, c) = 0;  // a 9 px hole in a flat wall
    for (int r = 0; r < 20; ++r)
        for (int c = 500; c < 520; ++c) at(s, r, c) = 0;  // 400 px: sky, not a dropout
    place(s);
    const auto st = stats_of(s);
    CHECK(st.small_holes == Approx(9.0 / (kW * kH)));
    CHECK(st.no_return == Approx(409.0 / (kW * kH)));
    CHECK(st.small_holes_edge == 0.0);  // the wall round it is flat
    CHECK(st.small_holes_dark == 0.0);  // and reflectivity 40
    // A dark wall (reflectivity 3) with one lost pixel: every pixel lies between two returns of
    // one surface, so the dark and the 4-8 m dropout are 1 in all pixels.
    auto t = sphere(5.0f, 3);
    at(t, 5, 50) = 0;
    place(t);
    const auto st2 = stats_of(t);
    CHECK(st2.small_holes_dark == 1.0);
    CHECK(st2.dark_dropout == Approx(1.0 / (kW * kH)).margin(1e-7));
    CHECK(st2.band_dropout[1] == Approx(1.0 / (kW * kH)).margin(1e-7));  // 4-8 m band
    CHECK(st2.band_dropout[0] != st2.band_dropout[0]);                   // NaN: no surface at 0-4 m
}

TEST_CASE("scan stats: a hole at a depth edge counts as next to the edge", "[scan_stats]") {
    auto s = sphere(8.0f);
    for (int r = 0; r < kH; ++r)
        for (int c = 0; c < 1000; ++c) at(s, r, c) = 3.0f;  // a 3 m person before an 8 m wall
    at(s, 8, 1000) = 0;                                     // lost right at the step
    at(s, 20, 1500) = 0;                                    // lost in the middle of the wall
    place(s);
    const auto st = stats_of(s);
    CHECK(st.small_holes == Approx(2.0 / (kW * kH)));
    CHECK(st.small_holes_edge == Approx(0.5));
}

TEST_CASE("scan stats: floating and lost pixels at depth steps", "[scan_stats]") {
    auto s = sphere(8.0f);
    for (int r = 0; r < kH; ++r)
        for (int c = 0; c < 1000; ++c) at(s, r, c) = 3.0f;
    at(s, 4, 999) = 5.5f;  // row 4: the edge pixel mixes both ranges
    at(s, 6, 999) = 0.0f;  // row 6: lost
    place(s);
    const auto st = stats_of(s);
    // The 3 m band has two edges (at column 1000 and where the azimuth wraps round), each seen by
    // two windows (the 3 m and the 8 m pixel in the middle): 4 per clean row. In rows 4 and 6
    // the odd pixel leaves one window at column 999, so 30 * 4 + 2 * 3.
    eval::ScanStatsAccumulator acc;
    eval::accumulate(s, acc);
    CHECK(acc.steps == 126);
    CHECK(acc.steps_floating == 1);
    CHECK(acc.steps_lost == 1);
    CHECK(st.steps_floating == Approx(1.0 / 126));
    // Over 12 m foreground: not a step this measure counts.
    auto far = sphere(40.0f);
    for (int r = 0; r < kH; ++r)
        for (int c = 0; c < 1000; ++c) at(far, r, c) = 20.0f;
    place(far);
    eval::ScanStatsAccumulator acc2;
    eval::accumulate(far, acc2);
    CHECK(acc2.steps == 0);
}

TEST_CASE("scan stats: plane-fit noise follows the added range noise", "[scan_stats]") {
    auto clean = sphere(5.0f);
    place(clean);
    CHECK(stats_of(clean).band_noise_mm[1] < 1.0);  // 4-8 m band
    auto noisy = sphere(5.0f);
    std::mt19937 gen(7);
    std::normal_distribution<float> n(0.0f, 0.010f);
    for (auto& r : noisy.range_m) r += n(gen);
    place(noisy);
    const auto st = stats_of(noisy);
    // The rms about a fitted plane of 25 points with 10 mm noise: ~9.4 mm on average, its 25th
    // percentile a little lower.
    CHECK(st.band_noise_mm[1] > 7.0);
    CHECK(st.band_noise_mm[1] < 10.0);
    CHECK(st.signal_noise_mm[2] == Approx(st.band_noise_mm[1]));  // all pixels at signal 200
    CHECK(std::isnan(st.band_noise_mm[0]));
}

TEST_CASE("scan stats: retro-reflectors and the blanking round them", "[scan_stats]") {
    auto s = sphere(5.0f);
    const size_t i = size_t(16) * kW + 700;
    s.reflectivity[i] = 200;
    at(s, 13, 700) = at(s, 14, 700) = at(s, 18, 700) = 0;  // 3 of the 6 rows round it lost
    place(s);
    const auto st = stats_of(s);
    CHECK(st.retro == Approx(1.0 / (kW * kH - 3)));
    CHECK(st.retro_blanking == Approx(0.5));
    CHECK(row_value(st, "retro_blanking") == Approx(50.0));
}

TEST_CASE("scan stats: intensities, near-IR striping and the shortest range", "[scan_stats]") {
    auto s = sphere(2.5f, 20);
    for (int r = 0; r < kH; ++r)
        for (int c = 0; c < kW; ++c)
            s.near_ir[size_t(r) * kW + size_t(c)] = uint16_t((r % 2 ? 600 : 400) + (c % 2) * 10);
    at(s, 3, 3) = 0.3f;
    s.signal[size_t(5) * kW + 5] = 50;
    at(s, 5, 5) = 0;  // a no-return pixel that still carries signal
    place(s);
    const auto st = stats_of(s);
    CHECK(st.refl_p50 == 20);
    CHECK(st.signal_median == 200);
    CHECK(st.signal_per_refl_2_3 == Approx(10.0));
    CHECK(std::isnan(st.signal_per_refl_8_12));
    CHECK(st.no_return_with_signal == 1.0);
    CHECK(st.min_range_m == Approx(0.3f));
    CHECK(st.nir_pixel_noise == 10.0);
    // Row medians 410/610 alternate: sd 100 over the median of row medians (610).
    CHECK(st.nir_striping == Approx(100.0 / 610.0));
}

TEST_CASE("scan stats: unmeasured columns are neither returns nor dropouts", "[scan_stats]") {
    auto s = sphere(5.0f);
    for (int r = 0; r < kH; ++r)
        for (int c = 300; c < 316; ++c) {  // a lost packet
            s.measured[size_t(r) * kW + size_t(c)] = 0;
            at(s, r, c) = 0;
        }
    place(s);
    const auto st = stats_of(s);
    CHECK(st.pixels == uint64_t(kW * kH - 16 * kH));
    CHECK(st.no_return == 0.0);
    CHECK(st.small_holes == 0.0);
}
