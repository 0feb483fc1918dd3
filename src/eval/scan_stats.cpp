// Scan statistics of issue 16, measured alike on real and simulated scans (see scan_stats.h).
#include "persontrack/eval/scan_stats.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "persontrack/ouster/destagger.h"

namespace persontrack::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSmallHole = 100;  // px: a no-return cluster smaller than this is a dropout
constexpr double kNearM = 12.0;  // m: "within 12 m" of the reflectivity and signal figures
constexpr int kHaloRows = 3;     // rows above and below a retro-reflector pixel

// Image access with the azimuth wrapping round; rows do not wrap.
struct View {
    const ScanImages& s;
    size_t at(int r, int c) const { return size_t(r) * size_t(s.w) + size_t((c + s.w) % s.w); }
    bool meas(int r, int c) const { return s.measured[at(r, c)] != 0; }
    float range(int r, int c) const { return s.range_m[at(r, c)]; }
    bool valid(int r, int c) const { return meas(r, c) && range(r, c) > 0; }
    bool lost(int r, int c) const { return meas(r, c) && range(r, c) <= 0; }
};

int band_of(const std::vector<Band>& bands, double v) {
    for (size_t k = 0; k < bands.size(); ++k)
        if (v >= bands[k].lo && v < bands[k].hi) return int(k);
    return -1;
}

double percentile(std::vector<float> v, double q) {
    if (v.empty()) return kNaN;
    const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    return v[k];
}

double ratio(uint64_t num, uint64_t den) { return den ? double(num) / double(den) : kNaN; }

// A depth edge in the 5x5 window: its returns span > 0.3 m and > 20 % of the nearest.
bool near_edge(const View& v, int r, int c) {
    float lo = 1e9f, hi = 0;
    for (int dr = -2; dr <= 2; ++dr)
        for (int dc = -2; dc <= 2; ++dc) {
            const int rr = r + dr;
            if (rr < 0 || rr >= v.s.h || !v.valid(rr, c + dc)) continue;
            lo = std::min(lo, v.range(rr, c + dc));
            hi = std::max(hi, v.range(rr, c + dc));
        }
    return hi > 0 && hi - lo > 0.3f && hi > 1.2f * lo;
}

// The median reflectivity of the returning 8-neighbours is 10 or less.
bool on_dark(const View& v, int r, int c) {
    std::vector<float> refl;
    for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
            const int rr = r + dr;
            if (rr < 0 || rr >= v.s.h || !v.valid(rr, c + dc)) continue;
            refl.push_back(float(v.s.reflectivity[v.at(rr, c + dc)]));
        }
    return !refl.empty() && percentile(refl, 0.5) <= 10.0;
}

// 4-connected no-return clusters; the small ones counted with where they lie.
void small_holes(const View& v, ScanStatsAccumulator& a) {
    const int w = v.s.w, h = v.s.h;
    std::vector<uint8_t> seen(size_t(w) * size_t(h), 0);
    std::vector<std::pair<int, int>> cluster, stack;
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
            if (seen[v.at(r, c)] || !v.lost(r, c)) continue;
            cluster.clear();
            stack = {{r, c}};
            seen[v.at(r, c)] = 1;
            while (!stack.empty() && cluster.size() < size_t(kSmallHole)) {
                const auto [pr, pc] = stack.back();
                stack.pop_back();
                cluster.push_back({pr, pc});
                const int nb[4][2] = {{pr - 1, pc}, {pr + 1, pc}, {pr, pc - 1}, {pr, pc + 1}};
                for (const auto& n : nb) {
                    if (n[0] < 0 || n[0] >= h || seen[v.at(n[0], n[1])] || !v.lost(n[0], n[1]))
                        continue;
                    seen[v.at(n[0], n[1])] = 1;
                    stack.push_back({n[0], (n[1] + w) % w});
                }
            }
            if (!stack.empty() || cluster.size() >= size_t(kSmallHole)) {
                // A large cluster (sky, out of range): mark the rest of it seen, count nothing.
                while (!stack.empty()) {
                    const auto [pr, pc] = stack.back();
                    stack.pop_back();
                    const int nb[4][2] = {{pr - 1, pc}, {pr + 1, pc}, {pr, pc - 1}, {pr, pc + 1}};
                    for (const auto& n : nb) {
                        if (n[0] < 0 || n[0] >= h || seen[v.at(n[0], n[1])] || !v.lost(n[0], n[1]))
                            continue;
                        seen[v.at(n[0], n[1])] = 1;
                        stack.push_back({n[0], (n[1] + w) % w});
                    }
                }
                continue;
            }
            for (const auto& [pr, pc] : cluster) {
                ++a.small_holes;
                a.small_holes_edge += near_edge(v, pr, pc);
                a.small_holes_dark += on_dark(v, pr, pc);
            }
        }
}

// The nearest return within 2 columns on one side (dir = -1 or +1), or -1.
int side_return(const View& v, int r, int c, int dir) {
    for (int k = 1; k <= 2; ++k)
        if (v.valid(r, c + dir * k))
            return c + dir * k;
        else if (!v.meas(r, c + dir * k))
            return -1;
    return -1;
}

// Dropout inside a surface: pixels between two returns of nearly one range (within 5 %).
void surface_dropout(const View& v, ScanStatsAccumulator& a) {
    for (int r = 0; r < v.s.h; ++r)
        for (int c = 0; c < v.s.w; ++c) {
            if (!v.meas(r, c)) continue;
            const int cl = side_return(v, r, c, -1), cr = side_return(v, r, c, +1);
            if (cl < 0 || cr < 0) continue;
            const float rl = v.range(r, cl), rr = v.range(r, cr);
            const float mean = 0.5f * (rl + rr);
            if (std::fabs(rl - rr) > 0.05f * mean) continue;
            const bool lost = v.lost(r, c);
            const int b = band_of(range_bands(), mean);
            if (b >= 0) {
                ++a.band_surface[size_t(b)];
                a.band_dropout[size_t(b)] += lost;
            }
            if (v.s.reflectivity[v.at(r, cl)] <= 5 && v.s.reflectivity[v.at(r, cr)] <= 5) {
                ++a.dark_surface;
                a.dark_dropout += lost;
            }
        }
}

// Sharp depth steps along rows: two flat sides, a gap > max(0.5 m, 20 %), foreground < 12 m;
// the pixel between them is lost, on one side, or "floating" inside the gap (mixed).
void depth_steps(const View& v, ScanStatsAccumulator& a) {
    for (int r = 0; r < v.s.h; ++r)
        for (int c = 0; c < v.s.w; ++c) {
            if (!v.meas(r, c)) continue;
            if (!v.valid(r, c - 2) || !v.valid(r, c - 1) || !v.valid(r, c + 1) ||
                !v.valid(r, c + 2))
                continue;
            const float ra = v.range(r, c - 1), rb = v.range(r, c + 1);
            const float lo = std::min(ra, rb), hi = std::max(ra, rb), gap = hi - lo;
            if (lo >= kNearM || gap < std::max(0.5f, 0.2f * lo)) continue;
            if (std::fabs(v.range(r, c - 2) - ra) > 0.1f * gap ||
                std::fabs(v.range(r, c + 2) - rb) > 0.1f * gap)
                continue;
            ++a.steps;
            const float m = v.range(r, c);
            if (m <= 0)
                ++a.steps_lost;
            else if (m > lo + 0.1f * gap && m < hi - 0.1f * gap)
                ++a.steps_floating;
        }
}

// 5x5 windows (every second row and column) of returns within 10 % of the centre's range: the
// rms distance to their best plane, by the centre's range band and signal band.
void plane_noise(const View& v, ScanStatsAccumulator& a) {
    const ScanImages& s = v.s;
    for (int r = 2; r + 2 < s.h; r += 2)
        for (int c = 0; c < s.w; c += 2) {
            if (!v.valid(r, c)) continue;
            const float r0 = v.range(r, c);
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
            bool ok = true;
            for (int dr = -2; dr <= 2 && ok; ++dr)
                for (int dc = -2; dc <= 2 && ok; ++dc) {
                    if (!v.valid(r + dr, c + dc) ||
                        std::fabs(v.range(r + dr, c + dc) - r0) > 0.1f * r0) {
                        ok = false;
                        break;
                    }
                    const float* p = &s.xyz[3 * v.at(r + dr, c + dc)];
                    const Eigen::Vector3d q(p[0], p[1], p[2]);
                    sum += q;
                    sq += q * q.transpose();
                }
            if (!ok) continue;
            const Eigen::Vector3d mean = sum / 25.0;
            const Eigen::Matrix3d cov = sq / 25.0 - mean * mean.transpose();
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
            es.computeDirect(cov, Eigen::EigenvaluesOnly);
            const float rms = float(std::sqrt(std::max(0.0, es.eigenvalues()(0))));
            const int b = band_of(range_bands(), r0);
            if (b >= 0) a.band_noise[size_t(b)].push_back(rms);
            if (!s.has_signal) continue;
            const int sb = band_of(signal_bands(), s.signal[v.at(r, c)]);
            if (sb >= 0) a.signal_noise[size_t(sb)].push_back(rms);
        }
}

// Reflectivity, signal, retro-reflectors and the blanking around them, signal without range.
void intensities(const View& v, ScanStatsAccumulator& a) {
    const ScanImages& s = v.s;
    std::vector<uint8_t> halo(s.range_m.size(), 0);
    for (int r = 0; r < s.h; ++r)
        for (int c = 0; c < s.w; ++c) {
            const size_t i = v.at(r, c);
            if (v.lost(r, c) && s.has_signal) a.no_return_signal += s.signal[i] > 20;
            if (!v.valid(r, c)) continue;
            ++a.valid;
            const float rng = s.range_m[i], refl = s.reflectivity[i];
            a.min_range_m = a.min_range_m > 0 ? std::min(a.min_range_m, rng) : rng;
            if (rng < kNearM) {
                a.refl_near.push_back(refl);
                if (s.has_signal) a.signal_near.push_back(s.signal[i]);
            }
            if (s.has_signal && refl > 0) {
                if (rng >= 2 && rng < 3) a.spr_2_3.push_back(float(s.signal[i]) / refl);
                if (rng >= 8 && rng < 12) a.spr_8_12.push_back(float(s.signal[i]) / refl);
            }
            if (refl <= 100) continue;
            ++a.retro;
            for (int dr = -kHaloRows; dr <= kHaloRows; ++dr)
                if (r + dr >= 0 && r + dr < s.h) halo[v.at(r + dr, c)] = 1;
        }
    for (int r = 0; r < s.h; ++r)
        for (int c = 0; c < s.w; ++c) {
            const size_t i = v.at(r, c);
            if (!halo[i] || !v.meas(r, c) || (v.valid(r, c) && s.reflectivity[i] > 100)) continue;
            ++a.retro_halo;
            a.retro_halo_lost += v.lost(r, c);
        }
}

// Near-IR level, per-row gain striping and pixel-to-pixel noise.
void near_ir(const View& v, ScanStatsAccumulator& a) {
    const ScanImages& s = v.s;
    if (!s.has_near_ir) return;
    std::vector<float> row, row_medians;
    for (int r = 0; r < s.h; ++r) {
        row.clear();
        for (int c = 0; c < s.w; ++c) {
            if (!v.meas(r, c)) continue;
            const float n = s.near_ir[v.at(r, c)];
            row.push_back(n);
            a.nir.push_back(n);
            if (v.meas(r, c + 1)) a.nir_diff.push_back(std::fabs(n - s.near_ir[v.at(r, c + 1)]));
        }
        if (!row.empty()) row_medians.push_back(float(percentile(row, 0.5)));
    }
    if (row_medians.size() < 2) return;
    const double med = percentile(row_medians, 0.5);
    double m = 0, q = 0;
    for (float x : row_medians) m += x;
    m /= double(row_medians.size());
    for (float x : row_medians) q += (x - m) * (x - m);
    if (med > 0) a.nir_stripe.push_back(std::sqrt(q / double(row_medians.size())) / med);
}

}  // namespace

const std::vector<Band>& range_bands() {
    static const std::vector<Band> b = {{0, 4}, {4, 8}, {8, 12}, {12, 16}, {16, 32}, {32, 64}};
    return b;
}

const std::vector<Band>& signal_bands() {
    static const std::vector<Band> b = {{10, 40}, {40, 100}, {100, 300}, {300, 1e9}};
    return b;
}

ScanImages make_scan_images(const ouster::LidarScan& scan, const ouster::SensorInfo& info,
                            const ouster::XYZLut& lut) {
    ScanImages s;
    s.w = scan.w;
    s.h = scan.h;
    const size_t n = size_t(s.w) * size_t(s.h);
    const auto& sh = info.pixel_shift_by_row;
    std::vector<float> rm(n);
    std::vector<uint16_t> refl(n);
    std::vector<uint8_t> meas(n);
    for (size_t i = 0; i < n; ++i) {
        rm[i] = float(scan.range[i]) * 0.001f;
        refl[i] = scan.reflectivity[i];
        meas[i] = (scan.status[i % size_t(s.w)] & 1u) != 0;
    }
    s.range_m = ouster::destaggered(rm, s.h, s.w, sh);
    s.reflectivity = ouster::destaggered(refl, s.h, s.w, sh);
    s.measured = ouster::destaggered(meas, s.h, s.w, sh);
    s.signal = ouster::destaggered(scan.signal, s.h, s.w, sh);
    s.near_ir = ouster::destaggered(scan.near_ir, s.h, s.w, sh);
    s.has_signal = std::any_of(s.signal.begin(), s.signal.end(), [](uint16_t x) { return x; });
    s.has_near_ir = std::any_of(s.near_ir.begin(), s.near_ir.end(), [](uint16_t x) { return x; });
    std::vector<float> xyz;
    ouster::cartesian(scan, lut, xyz);
    s.xyz.resize(3 * n);
    std::vector<float> comp(n);
    for (int k = 0; k < 3; ++k) {
        for (size_t i = 0; i < n; ++i) comp[i] = xyz[3 * i + size_t(k)];
        const std::vector<float> d = ouster::destaggered(comp, s.h, s.w, sh);
        for (size_t i = 0; i < n; ++i) s.xyz[3 * i + size_t(k)] = d[i];
    }
    return s;
}

void accumulate(const ScanImages& s, ScanStatsAccumulator& a) {
    a.band_surface.resize(range_bands().size(), 0);
    a.band_dropout.resize(range_bands().size(), 0);
    a.band_noise.resize(range_bands().size());
    a.signal_noise.resize(signal_bands().size());
    const View v{s};
    ++a.scans;
    for (size_t i = 0; i < s.range_m.size(); ++i) {
        a.pixels += s.measured[i] != 0;
        a.no_return += s.measured[i] && s.range_m[i] <= 0;
    }
    a.has_signal = a.has_signal || s.has_signal;
    a.has_near_ir = a.has_near_ir || s.has_near_ir;
    small_holes(v, a);
    surface_dropout(v, a);
    depth_steps(v, a);
    plane_noise(v, a);
    intensities(v, a);
    near_ir(v, a);
}

ScanStats finish(const ScanStatsAccumulator& a) {
    ScanStats s;
    s.scans = a.scans;
    s.pixels = a.pixels;
    s.no_return = ratio(a.no_return, a.pixels);
    s.small_holes = ratio(a.small_holes, a.pixels);
    s.small_holes_edge = ratio(a.small_holes_edge, a.small_holes);
    s.small_holes_dark = ratio(a.small_holes_dark, a.small_holes);
    s.dark_dropout = ratio(a.dark_dropout, a.dark_surface);
    for (size_t b = 0; b < range_bands().size(); ++b) {
        s.band_dropout.push_back(
            b < a.band_surface.size() ? ratio(a.band_dropout[b], a.band_surface[b]) : kNaN);
        s.band_noise_mm.push_back(b < a.band_noise.size() && a.band_noise[b].size() >= 20
                                      ? 1000.0 * percentile(a.band_noise[b], 0.25)
                                      : kNaN);
    }
    for (size_t b = 0; b < signal_bands().size(); ++b)
        s.signal_noise_mm.push_back(b < a.signal_noise.size() && a.signal_noise[b].size() >= 20
                                        ? 1000.0 * percentile(a.signal_noise[b], 0.25)
                                        : kNaN);
    s.steps_floating = ratio(a.steps_floating, a.steps);
    s.steps_lost = ratio(a.steps_lost, a.steps);
    s.refl_p5 = percentile(a.refl_near, 0.05);
    s.refl_p50 = percentile(a.refl_near, 0.5);
    s.refl_p95 = percentile(a.refl_near, 0.95);
    s.retro = ratio(a.retro, a.valid);
    s.retro_blanking = ratio(a.retro_halo_lost, a.retro_halo);
    s.signal_median = percentile(a.signal_near, 0.5);
    s.signal_per_refl_2_3 = percentile(a.spr_2_3, 0.5);
    s.signal_per_refl_8_12 = percentile(a.spr_8_12, 0.5);
    s.no_return_with_signal = a.has_signal ? ratio(a.no_return_signal, a.no_return) : kNaN;
    s.nir_p5 = percentile(a.nir, 0.05);
    s.nir_p95 = percentile(a.nir, 0.95);
    s.nir_pixel_noise = percentile(a.nir_diff, 0.5);
    double stripe = 0;
    for (double x : a.nir_stripe) stripe += x;
    s.nir_striping = a.nir_stripe.empty() ? kNaN : stripe / double(a.nir_stripe.size());
    s.min_range_m = a.valid ? a.min_range_m : kNaN;
    return s;
}

std::vector<StatRow> stat_rows(const ScanStats& s) {
    auto pct = [](double x) { return 100.0 * x; };
    std::vector<StatRow> t = {
        {"no_return", "no return, all (% of measured pixels)", pct(s.no_return)},
        {"small_holes", "no return in clusters < 100 px (%)", pct(s.small_holes)},
        {"small_holes_edge", "  of those next to a depth edge (%)", pct(s.small_holes_edge)},
        {"small_holes_dark", "  of those on dark surfaces, refl <= 10 (%)",
         pct(s.small_holes_dark)},
        {"dark_dropout", "dropout on dark surfaces, refl <= 5 (%)", pct(s.dark_dropout)},
    };
    const auto& rb = range_bands();
    for (size_t b = 0; b < rb.size(); ++b)
        t.push_back(
            {"band_dropout_" + std::to_string(int(rb[b].lo)) + "_" + std::to_string(int(rb[b].hi)),
             "dropout on surfaces " + std::to_string(int(rb[b].lo)) + "-" +
                 std::to_string(int(rb[b].hi)) + " m (%)",
             pct(s.band_dropout[b])});
    t.push_back({"steps_floating", "floating mixed pixel at depth steps, fg < 12 m (% of steps)",
                 pct(s.steps_floating)});
    t.push_back({"steps_lost", "no return at depth steps (% of steps)", pct(s.steps_lost)});
    for (size_t b = 0; b < rb.size(); ++b)
        t.push_back(
            {"noise_mm_" + std::to_string(int(rb[b].lo)) + "_" + std::to_string(int(rb[b].hi)),
             "range noise, p25 of 5x5 plane rms, " + std::to_string(int(rb[b].lo)) + "-" +
                 std::to_string(int(rb[b].hi)) + " m (mm)",
             s.band_noise_mm[b]});
    const char* sig_keys[] = {"10_40", "40_100", "100_300", "300_up"};
    const char* sig_labels[] = {"10-40", "40-100", "100-300", "> 300"};
    for (size_t b = 0; b < signal_bands().size(); ++b)
        t.push_back({std::string("noise_mm_signal_") + sig_keys[b],
                     std::string("range noise at signal ") + sig_labels[b] + " (mm)",
                     s.signal_noise_mm[b]});
    const std::vector<StatRow> rest = {
        {"refl_p5", "reflectivity within 12 m, 5th percentile", s.refl_p5},
        {"refl_p50", "reflectivity within 12 m, median", s.refl_p50},
        {"refl_p95", "reflectivity within 12 m, 95th percentile", s.refl_p95},
        {"retro", "retro-reflective returns, refl > 100 (%)", pct(s.retro)},
        {"retro_blanking", "no return within +-3 rows of a retro-reflector (%)",
         pct(s.retro_blanking)},
        {"signal_median", "signal within 12 m, median", s.signal_median},
        {"signal_per_refl_2_3", "signal per reflectivity unit at 2-3 m", s.signal_per_refl_2_3},
        {"signal_per_refl_8_12", "signal per reflectivity unit at 8-12 m", s.signal_per_refl_8_12},
        {"no_return_with_signal", "no-return pixels with signal > 20 (%)",
         pct(s.no_return_with_signal)},
        {"nir_p5", "near-IR 5th percentile", s.nir_p5},
        {"nir_p95", "near-IR 95th percentile", s.nir_p95},
        {"nir_striping", "near-IR row striping (sd of row medians / median)", s.nir_striping},
        {"nir_pixel_noise", "near-IR pixel noise (median |step| between columns)",
         s.nir_pixel_noise},
        {"min_range_m", "shortest valid range (m)", s.min_range_m},
    };
    t.insert(t.end(), rest.begin(), rest.end());
    return t;
}

}  // namespace persontrack::eval
