// The "ouster" sensor model: the cast scene through a real sensor's response (sensor_response.h).
// Figures come from `persontrack scan-stats` on the real captures (docs/simulator-realism.md).
#include "persontrack/sim/sensor_response.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "persontrack/sim/rng.h"

namespace persontrack::sim {
namespace {

struct Point {
    double range_m, per_unit;
};

// Signal per reflectivity unit (median signal / reflectivity, which cancels incidence) at the
// ranges of the real captures; log-linear between, 1/r^2 beyond the last point. The near field
// is weak (receive optics parallax), so it is far from 1/r^2 inside 10 m.
// OS1: OS-1-32-G FW 2.1.1 (2.9 at 2-3 m, 8.2 at 8-12 m); OS0: OS-0-32-U1 FW 2.2 (6.0 / 2.6);
// OS2: OS-2-128 FW 2.3 (3.2 at 8-12 m; nearer than 4 m it sees little, taken as OS1's).
const std::array<Point, 6> kOs1 = {{{0.25, 0.4}, {1, 1.2}, {2.5, 2.9}, {5, 5}, {10, 8}, {14, 8}}};
const std::array<Point, 6> kOs0 = {{{0.25, 1.5}, {1, 4}, {2.5, 6}, {5, 4.5}, {10, 3.8}, {14, 3.2}}};
const std::array<Point, 6> kOs2 = {
    {{0.25, 0.4}, {1, 1.2}, {2.5, 2.9}, {5, 3.1}, {10, 3.2}, {30, 3.2}}};

const std::array<FamilyResponse, 3> kFamilies = {{
    // min range: shortest valid return 0.24 m (OS-0-128 FW 2.3), 0.27 m (OS-1-32-U0 FW 1.14).
    // divergence: Ouster data sheets (OS0 0.35 deg, OS1 0.18 deg, OS2 0.09 deg FWHM).
    // far exponent: OS0 reaches 35-50 m where OS1 reaches 100-120 (data sheets), and OS-0-32
    // loses 5.5-25 % of surface pixels at 16-32 m (OS1: 2.9-4 %).
    {"OS0", 1.0, 3, 0.25, 0.20},  // 0.35 sent; 0.20 gives OS-0's 0-4.6 % floating steps
    {"OS1", 1.0, 2, 0.25, 0.18},
    {"OS2", 1.0, 2, 0.25, 0.18},  // 0.09 sent, but OS-2-128 shows OS1's edge holes
}};

const std::array<Point, 6>& table_of(const FamilyResponse& f) {
    return f.family[2] == '0' ? kOs0 : f.family[2] == '2' ? kOs2 : kOs1;
}

// Mixed pixels: given the footprint straddles an edge, the share reported inside the gap and
// the share lost (fitted to the depth-step figures of the real captures: 1.6-12 % of steps
// floating, 1.2-9.5 % lost).
constexpr double kFloat = 0.30, kEdgeLost = 0.07;
// Real 5x5 plane fits at their quietest: 2.5-4 mm within 8 m, 12-46 mm at 16-32 m.
constexpr double kRoughnessM = 0.002, kRoughnessPerM = 0.0005;
constexpr double kBaseDropout = 0.010;  // unexplained isolated dropouts (small holes off edges)
// Retro-reflectors: blanking within +-3 rows (real: 6-51 % no return), some ghosts at their range.
constexpr int kBloomRows = 3;
constexpr double kBloomBlank = 0.35, kBloomGhost = 0.10;

double lerp_log(const Point& a, const Point& b, double r) {
    const double u =
        (std::log(r) - std::log(a.range_m)) / (std::log(b.range_m) - std::log(a.range_m));
    return a.per_unit + u * (b.per_unit - a.per_unit);
}

// Per-beam near-IR gain (real row striping 0.17-0.24: sd of row medians / median): a fixed
// property of the unit, the same every frame.
double nir_gain(int row) {
    Rng g(mix_seed(0x4e4952, uint64_t(row), 3));
    return std::exp(0.2 * g.normal());
}

double unit_uniform(uint64_t seed, size_t i, uint64_t stream) {
    Rng g(mix_seed(seed, uint64_t(i), stream));
    return g.uniform();
}

// The neighbour across a depth edge whose footprint this pixel shares, or -1.
long straddled(const CastImage& c, const FamilyResponse& f, int r, int col, Rng& rng) {
    const size_t i = size_t(r) * size_t(c.w) + size_t(col);
    const float t = c.t[i];
    auto edge_to = [&](long j) {
        const float tj = c.t[size_t(j)];
        return tj <= 0 || std::fabs(tj - t) > std::max(0.1f, 0.05f * t);
    };
    // Chance the edge between two pixel centres lies inside this pixel's half footprint.
    const double ph = std::min(0.5, 0.5 * f.divergence_deg / c.column_spacing_deg);
    const double pv = std::min(0.5, 0.5 * f.divergence_deg / c.row_spacing_deg);
    const long left = long(r) * c.w + (col + c.w - 1) % c.w;
    const long right = long(r) * c.w + (col + 1) % c.w;
    if (edge_to(left) && rng.uniform() < ph) return left;
    if (edge_to(right) && rng.uniform() < ph) return right;
    const int dcol = (col + c.pixel_shift[size_t(r)]) % c.w;  // destaggered column
    for (int dr : {-1, 1}) {
        const int rr = r + dr;
        if (rr < 0 || rr >= c.h) continue;
        const long j = long(rr) * c.w + ((dcol - c.pixel_shift[size_t(rr)]) % c.w + c.w) % c.w;
        if (edge_to(j) && rng.uniform() < pv) return j;
    }
    return -1;
}

// What a pixel without a return carries as signal: real no-return pixels show signal > 20 in
// 3.5-24 % of cases (most of them sky with none), so some keep the light that came back.
uint16_t lost_signal(uint16_t sig, Rng& rng) { return rng.uniform() < 0.15 ? sig : uint16_t(0); }

uint8_t reported_reflectivity(double albedo, double cosi, Rng& rng) {
    // Calibrated for range, not incidence: a Lambertian surface reads albedo * cos.
    const double refl = albedo * (albedo > 1.0 ? 1.0 : cosi) * (1.0 + 0.08 * rng.normal());
    return uint8_t(refl <= 1.0 ? std::clamp(std::lround(refl * 100.0), 1L, 100L)
                               : std::clamp(100L + std::lround((refl - 1.0) * 20.0), 101L, 255L));
}

void shade(const CastImage& c, const std::vector<Material>& mats, const FamilyResponse& f, int r,
           int col, Rng& rng, uint32_t max_mm, ouster::LidarScan& scan) {
    const size_t i = size_t(r) * size_t(c.w) + size_t(col);
    scan.range[i] = 0;
    scan.signal[i] = 0;
    scan.reflectivity[i] = 0;
    if (!c.measured[i]) {
        scan.near_ir[i] = 0;
        return;
    }
    const int mi = c.material[i];
    const Material* m = mi >= 0 ? &mats[size_t(mi)] : nullptr;
    const double nir = nir_gain(r) * (100.0 + 2000.0 * (m ? m->ambient : 0.05));
    scan.near_ir[i] = uint16_t(std::clamp(nir + 1.2 * std::sqrt(nir) * rng.normal(), 0.0, 65535.0));
    const double t = c.t[i];
    if (!m || t < f.min_range_m) return;
    const double expected = 100.0 * m->reflectivity * c.cosi[i] * signal_per_reflectivity(f, t);
    const double photons = std::max(0.0, expected + std::sqrt(expected) * rng.normal());
    const uint16_t sig = uint16_t(std::min(photons, 65535.0));
    double range = t;
    const long j = straddled(c, f, r, col, rng);
    const double u_edge = rng.uniform(), u_det = rng.uniform();
    if (j >= 0) {
        const float tj = c.t[size_t(j)];
        if (tj > 0 && u_edge < kFloat)
            range = t + (0.15 + 0.7 * rng.uniform()) * (tj - t);
        else if (u_edge < kFloat + kEdgeLost) {
            scan.signal[i] = lost_signal(sig, rng);  // light came back, no single peak
            return;
        }
    }
    const double p = detection_probability(photons) * (1.0 - m->dropout) * (1.0 - kBaseDropout);
    if (u_det >= p) {
        scan.signal[i] = lost_signal(sig, rng);
        return;
    }
    // Surfaces are not planar to the millimetre (texture, seams, cloth folds, uneven floors): a
    // perpendicular roughness, growing with the patch a window of pixels spans (so with range),
    // that a ray at incidence i sees stretched by 1 / cos i.
    const double rough = std::min((kRoughnessM + kRoughnessPerM * t) / c.cosi[i], 0.2);
    range += std::hypot(range_sigma_m(photons, t), rough) * rng.normal();
    const uint32_t mm = uint32_t(std::clamp<double>(std::lround(range * 1000.0), 0.0, max_mm));
    if (mm == 0) return;
    scan.range[i] = mm;
    scan.signal[i] = std::max<uint16_t>(sig, 1);
    scan.reflectivity[i] = reported_reflectivity(m->reflectivity, c.cosi[i], rng);
}

// Blooming: pixels within +-3 rows (and a column either side) of a retro-reflector return are
// blanked or report the reflector's range; each pixel decides once per frame.
void bloom(const CastImage& c, uint64_t seed, ouster::LidarScan& scan) {
    const ouster::LidarScan before = scan;  // decide on the unbloomed image
    for (int r = 0; r < c.h; ++r)
        for (int col = 0; col < c.w; ++col) {
            const size_t i = size_t(r) * size_t(c.w) + size_t(col);
            if (before.range[i] == 0 || before.reflectivity[i] <= 100) continue;
            const int dcol = (col + c.pixel_shift[size_t(r)]) % c.w;
            for (int dr = -kBloomRows; dr <= kBloomRows; ++dr)
                for (int dc = -1; dc <= 1; ++dc) {
                    const int rr = r + dr;
                    if (rr < 0 || rr >= c.h) continue;
                    const int sc = ((dcol + dc - c.pixel_shift[size_t(rr)]) % c.w + c.w) % c.w;
                    const size_t k = size_t(rr) * size_t(c.w) + size_t(sc);
                    if (!c.measured[k] || before.reflectivity[k] > 100) continue;
                    const double u = unit_uniform(seed, k, 9);
                    if (u < kBloomBlank) {  // a few of them keep their own light as signal
                        scan.range[k] = 0;
                        scan.reflectivity[k] = 0;
                        if (u > 0.15 * kBloomBlank) scan.signal[k] = 0;
                    } else if (u < kBloomBlank + kBloomGhost) {
                        scan.range[k] = before.range[i];
                        scan.signal[k] = std::max(scan.signal[k], uint16_t(before.signal[i] / 4));
                        scan.reflectivity[k] = uint8_t(std::max<int>(before.reflectivity[k], 60));
                    }
                }
        }
}

}  // namespace

const FamilyResponse& family_response(const std::string& prod_line) {
    if (prod_line.rfind("OS-0", 0) == 0 || prod_line.rfind("OS0", 0) == 0) return kFamilies[0];
    if (prod_line.rfind("OS-2", 0) == 0 || prod_line.rfind("OS2", 0) == 0) return kFamilies[2];
    return kFamilies[1];
}

double signal_per_reflectivity(const FamilyResponse& f, double r) {
    const auto& tb = table_of(f);
    r = std::max(r, tb.front().range_m);
    for (size_t k = 1; k < tb.size(); ++k)
        if (r <= tb[k].range_m) return f.signal_scale * lerp_log(tb[k - 1], tb[k], r);
    const double last = tb.back().range_m;
    return f.signal_scale * tb.back().per_unit * std::pow(last / r, f.far_exponent);
}

double range_sigma_m(double signal, double range_m) {
    // Plane-fit noise vs signal in the real captures: 7-36 mm at signal 10-40, 6-10 mm > 300;
    // and by range 2.5-16 mm within 4 m, 12-46 mm at 16-32 m (data sheet: precision falls
    // with range).
    const double s = std::max(signal, 1.0), r = 0.0005 * range_m;
    return std::sqrt(0.0065 * 0.0065 + 0.10 * 0.10 / s + r * r);
}

double detection_probability(double signal) {
    // Faint returns: half are reported near 2.5 photons (the weakest valid returns of the
    // captures), nearly all above 7; real floors at grazing incidence rarely drop out.
    return 1.0 / (1.0 + std::exp(-(signal - 2.5) / 0.8));
}

void ouster_response(const CastImage& cast, const std::vector<Material>& materials,
                     const FamilyResponse& family, uint64_t seed, uint32_t max_range_mm,
                     ouster::LidarScan& scan) {
    Rng rng(mix_seed(seed, 0, 5));
    for (int r = 0; r < cast.h; ++r)
        for (int c = 0; c < cast.w; ++c)
            shade(cast, materials, family, r, c, rng, max_range_mm, scan);
    bloom(cast, seed, scan);
}

}  // namespace persontrack::sim
