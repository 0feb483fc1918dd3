// Tilt from the accelerometer or the floor, and the rotation into the gravity-aligned frame.
#include "persontrack/perception/level_frame.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "persontrack/numeric.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/lanes.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

namespace {

constexpr size_t kMaxSamples = 200;       // 2 s of still IMU samples at 100 Hz
constexpr double kAccelTolerance = 0.1;   // g: |a| further from 1 g is no resting reading
constexpr float kFloorMaxTiltDeg = 30.f;  // the floor search covers pitch and roll up to this
constexpr float kFloorMinHeight = 0.3f;   // m the sensor must stand above the floor
constexpr float kBin = 0.04f;             // m, height bins of the floor search
constexpr float kFloorBand = 0.06f;       // m off the found floor height for the plane fit
constexpr size_t kMaxVoxels = 4000;       // voxel means the search scores (evenly drawn)
constexpr int kMinFloorPoints = 50;       // voxels
constexpr float kRivalDeg = 5.f;          // tilts this far from the best are its rivals
constexpr float kFloorPeak = 1.5f;        // the floor's band holds this many times a rival's
constexpr float kFloorShare = 0.05f;      // and at least this share of the points

float deg(float rad) { return rad * 180.f / kPi<float>; }
float rad(float deg) { return deg * kPi<float> / 180.f; }

struct Sample {
    Eigen::Vector3f m;
    float w;  // voxels it stands for (each about the same area of surface)
};

Eigen::Vector3f up_of(float pitch_deg, float roll_deg) {
    const float p = rad(pitch_deg), r = rad(roll_deg);
    return {-std::sin(p), std::sin(r) * std::cos(p), std::cos(r) * std::cos(p)};
}

// The samples' coordinates apart, for floor_score's lanes; every sample weighs the same.
struct SampleSet {
    std::vector<Sample> s;
    std::vector<float> x, y, z;
    float w = 1;
};

using lanes::kLanes;
using lanes::Lanes;
using lanes::load_lanes;
using lanes::Mask;
constexpr int kBins = 500;  // of the floor search: 20 m below the sensor

// Points in the most populated 2-bin height band below the sensor when "up" is u: the floor
// gathers into one band only at the right tilt (a wrong one smears it over the room). Bins count
// samples: whole numbers times the one weight are the floats the weights summed to before.
float floor_score(const SampleSet& s, const Eigen::Vector3f& u, float* height) {
    // Eight histograms (lanes times odd and even steps), so that a run of samples in one bin is
    // no long chain of increments through memory; what is above the floor band or beyond goes
    // to one of eight spare bins for the same reason. At most kMaxVoxels samples: 16 bits do.
    constexpr int kHists = 2 * int(kLanes), kSpare = 8;
    uint16_t hists[kHists][kBins + kSpare] = {};
    const float ux = u.x(), uy = u.y(), uz = u.z();
    const size_t n = s.x.size();
    size_t i = 0;
    for (int step = 0; i + kLanes <= n; i += kLanes, ++step) {
        // Depth below the sensor, -u.dot(m) in Eigen's order (x + (y + z)).
        const Lanes h =
            -(load_lanes(&s.x[i]) * ux + (load_lanes(&s.y[i]) * uy + load_lanes(&s.z[i]) * uz));
        const Mask b = __builtin_convertvector(h / kBin, Mask);  // truncated, as int(h / kBin)
        const Mask in = ~(h < kFloorMinHeight) & (b >= 0) & (b < kBins);
        const Mask bin = (b & in) | ((kBins + (step & (kSpare - 1))) & ~in);
        uint16_t(*hist)[kBins + kSpare] = hists + (step & 1) * kLanes;
        for (size_t k = 0; k < kLanes; ++k) ++hist[k][bin[k]];
    }
    for (; i < n; ++i) {
        const float h = -(s.x[i] * ux + (s.y[i] * uy + s.z[i] * uz));
        const int b = int(h / kBin);
        if (!(h < kFloorMinHeight) && b < kBins) ++hists[0][b];
    }
    int hist[kBins] = {};
    for (int k = 0; k < kHists; ++k)
        for (int b = 0; b < kBins; ++b) hist[b] += hists[k][b];
    int best = 0;
    for (int b = 0; b + 1 < kBins; ++b)
        if (hist[b] + hist[b + 1] > best) {
            best = hist[b] + hist[b + 1];
            if (height) *height = (b + 1) * kBin;
        }
    return float(best) * s.w;
}

struct GridBest {
    float pitch = 0, roll = 0, score = -1;
    float rival = 0;  // the best score more than kRivalDeg away: a floor stands out from it
};

// The best (pitch, roll) on a grid of `step` degrees within `half` degrees of (p0, r0).
GridBest search(const SampleSet& s, float half, float step, float p0, float r0) {
    const int n = int(std::lround(half / step));
    std::vector<float> score(size_t(2 * n + 1) * size_t(2 * n + 1));
    GridBest b;
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j) {
            const float sc = floor_score(s, up_of(p0 + i * step, r0 + j * step), nullptr);
            score[size_t(i + n) * size_t(2 * n + 1) + size_t(j + n)] = sc;
            if (sc > b.score) {
                b.score = sc;
                b.pitch = p0 + i * step;
                b.roll = r0 + j * step;
            }
        }
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
            if (std::max(std::fabs(p0 + i * step - b.pitch), std::fabs(r0 + j * step - b.roll)) >
                kRivalDeg)
                b.rival =
                    std::max(b.rival, score[size_t(i + n) * size_t(2 * n + 1) + size_t(j + n)]);
    return b;
}

// Least-squares plane of the samples within kFloorBand of the floor at depth `h` under u.
bool fit_floor(const std::vector<Sample>& s, Eigen::Vector3f& u, float& h) {
    Eigen::Vector3d m(0, 0, 0);
    double w = 0;
    for (const Sample& v : s)
        if (std::fabs(-u.dot(v.m) - h) < kFloorBand) {
            m += v.m.cast<double>() * v.w;
            w += v.w;
        }
    if (w < kMinFloorPoints) return false;
    m /= w;
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (const Sample& v : s)
        if (std::fabs(-u.dot(v.m) - h) < kFloorBand) {
            const Eigen::Vector3d e = v.m.cast<double>() - m;
            c += e * e.transpose() * v.w;
        }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c / w);
    Eigen::Vector3f n = es.eigenvectors().col(0).cast<float>();
    if (n.dot(u) < 0) n = -n;
    if (n.dot(u) < std::cos(rad(2.f))) return false;  // the fit left the band's plane
    u = n;
    h = -n.dot(m.cast<float>());
    return true;
}

}  // namespace

const char* to_string(TiltSource source) {
    switch (source) {
        case TiltSource::Imu:
            return "imu";
        case TiltSource::Floor:
            return "floor";
        default:
            return "none";
    }
}

void GravityEstimator::add(const ImuReading& r, const LevelParams& p) {
    const Eigen::Vector3d a(r.accel_g[0], r.accel_g[1], r.accel_g[2]);
    const Eigen::Vector3d g(r.gyro_dps[0], r.gyro_dps[1], r.gyro_dps[2]);
    if (!a.allFinite() || !g.allFinite()) return;
    if (g.norm() > p.imu_still_dps) {  // turning: the average starts again once still
        samples_.clear();
        return;
    }
    if (std::fabs(a.norm() - 1.0) > kAccelTolerance) return;  // a knock, not gravity
    samples_.push_back(a);
    if (samples_.size() > kMaxSamples) samples_.pop_front();
}

bool GravityEstimator::up(const LevelParams& p, Eigen::Vector3f& out) const {
    if (samples_.empty() || int(samples_.size()) < p.imu_min_samples) return false;
    Eigen::Vector3d sum(0, 0, 0);
    for (const Eigen::Vector3d& a : samples_) sum += a;
    if (sum.norm() <= 0) return false;
    out = (sum / sum.norm()).cast<float>();
    return true;
}

bool floor_up(const VoxelSet& voxels, Eigen::Vector3f& out) {
    SampleSet s;
    const size_t n = voxels.voxels.size();
    const size_t stride = std::max<size_t>(1, (n + kMaxVoxels - 1) / kMaxVoxels);
    s.w = float(stride);  // by area: far floor counts
    for (size_t i = 0; i < n; i += stride) {
        const SuperVoxel& v = voxels.voxels[i];
        if (v.count < 2) continue;
        s.s.push_back({v.mean, s.w});
        s.x.push_back(v.mean.x());
        s.y.push_back(v.mean.y());
        s.z.push_back(v.mean.z());
    }
    if (s.s.empty()) return false;
    float total = 0, h = 0;
    for (const Sample& v : s.s) total += v.w;
    // Coarse, then finer around the best. A floor gathers into one band at one tilt only; a
    // view with little floor (a level sensor low in an office) has no such peak: no estimate.
    const GridBest coarse = search(s, kFloorMaxTiltDeg, 1.f, 0.f, 0.f);
    if (coarse.score < kFloorPeak * coarse.rival || coarse.score < kFloorShare * total)
        return false;
    const GridBest fine = search(s, 1.f, 0.1f, coarse.pitch, coarse.roll);
    Eigen::Vector3f u = up_of(fine.pitch, fine.roll);
    if (floor_score(s, u, &h) < kMinFloorPoints) return false;
    for (int k = 0; k < 2; ++k)
        if (!fit_floor(s.s, u, h)) return false;
    out = u;
    return true;
}

Tilt tilt_of(const Eigen::Vector3f& up, TiltSource source) {
    // up = (-sin p, sin r cos p, cos r cos p) for the simulator's R_y(p) R_x(r) mount.
    const Eigen::Vector3f u = up.normalized();
    Tilt t;
    t.source = source;
    t.pitch_deg = deg(std::atan2(-u.x(), std::hypot(u.y(), u.z())));
    t.roll_deg = deg(std::atan2(u.y(), u.z()));
    return t;
}

Eigen::Matrix3f level_rotation(const Tilt& t) {
    const float p = t.pitch_deg * kPi<float> / 180.f, r = t.roll_deg * kPi<float> / 180.f;
    return (Eigen::AngleAxisf(p, Eigen::Vector3f::UnitY()) *
            Eigen::AngleAxisf(r, Eigen::Vector3f::UnitX()))
        .toRotationMatrix();
}

void level_scan(const ScanPoints& in, const Eigen::Matrix3f& R, ScanPoints& out) {
    const size_t n = size_t(in.w) * in.h;
    if (out.w != in.w || out.h != in.h || out.x.size() != n) out.resize(in.w, in.h);
    out.frame_id = in.frame_id;
    out.sensor_time_ns = in.sensor_time_ns;
    out.range_m = in.range_m;
    out.signal = in.signal;
    out.reflectivity = in.reflectivity;
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3f d = R * Eigen::Vector3f(in.dir_x[i], in.dir_y[i], in.dir_z[i]);
        out.dir_x[i] = d.x();
        out.dir_y[i] = d.y();
        out.dir_z[i] = d.z();
        const Eigen::Vector3f q = R * Eigen::Vector3f(in.x[i], in.y[i], in.z[i]);
        out.x[i] = q.x();
        out.y[i] = q.y();
        out.z[i] = q.z();
    }
}

void tracks_to_sensor(const Eigen::Matrix3f& to_level, std::vector<TrackOutput>& tracks) {
    const Eigen::Matrix3f back = to_level.transpose();
    for (TrackOutput& t : tracks) {
        const Eigen::Vector3f c = back * Eigen::Vector3f(t.x, t.y, t.z);
        const Eigen::Vector3f v = back * Eigen::Vector3f(t.vx, t.vy, 0.f);
        t.x = c.x();
        t.y = c.y();
        t.z = c.z();
        t.vx = v.x();
        t.vy = v.y();
    }
}

}  // namespace persontrack::perception
