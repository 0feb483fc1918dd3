// The floor-tilt search as it was before level_frame.cpp counted its histogram in lanes (git
// f1b5f44, floor_up and its helpers, verbatim): the reference the test compares floor_up with
// bit for bit, and bench_background's baseline run in the same process.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "persontrack/numeric.h"
#include "persontrack/perception/supervoxel.h"

namespace pt_previous::floor {

using persontrack::kPi;
using persontrack::perception::SuperVoxel;
using persontrack::perception::VoxelSet;

constexpr float kFloorMaxTiltDeg = 30.f;  // the floor search covers pitch and roll up to this
constexpr float kFloorMinHeight = 0.3f;   // m the sensor must stand above the floor
constexpr float kBin = 0.04f;             // m, height bins of the floor search
constexpr float kFloorBand = 0.06f;       // m off the found floor height for the plane fit
constexpr size_t kMaxVoxels = 4000;       // voxel means the search scores (evenly drawn)
constexpr int kMinFloorPoints = 50;       // voxels
constexpr float kRivalDeg = 5.f;          // tilts this far from the best are its rivals
constexpr float kFloorPeak = 1.5f;        // the floor's band holds this many times a rival's
constexpr float kFloorShare = 0.05f;      // and at least this share of the points

inline float deg(float rad) { return rad * 180.f / kPi<float>; }
inline float rad(float deg) { return deg * kPi<float> / 180.f; }

struct Sample {
    Eigen::Vector3f m;
    float w;  // voxels it stands for (each about the same area of surface)
};

inline Eigen::Vector3f up_of(float pitch_deg, float roll_deg) {
    const float p = rad(pitch_deg), r = rad(roll_deg);
    return {-std::sin(p), std::sin(r) * std::cos(p), std::cos(r) * std::cos(p)};
}

// Points in the most populated 2-bin height band below the sensor when "up" is u: the floor
// gathers into one band only at the right tilt (a wrong one smears it over the room).
inline float floor_score(const std::vector<Sample>& s, const Eigen::Vector3f& u, float* height) {
    constexpr int kBins = 500;  // 20 m below the sensor
    float hist[kBins] = {};
    for (const Sample& v : s) {
        const float h = -u.dot(v.m);  // depth below the sensor
        if (h < kFloorMinHeight) continue;
        const int b = int(h / kBin);
        if (b < kBins) hist[b] += v.w;
    }
    float best = 0;
    for (int b = 0; b + 1 < kBins; ++b)
        if (hist[b] + hist[b + 1] > best) {
            best = hist[b] + hist[b + 1];
            if (height) *height = (b + 1) * kBin;
        }
    return best;
}

struct GridBest {
    float pitch = 0, roll = 0, score = -1;
    float rival = 0;  // the best score more than kRivalDeg away: a floor stands out from it
};

// The best (pitch, roll) on a grid of `step` degrees within `half` degrees of (p0, r0).
inline GridBest search(const std::vector<Sample>& s, float half, float step, float p0, float r0) {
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
inline bool fit_floor(const std::vector<Sample>& s, Eigen::Vector3f& u, float& h) {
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

inline bool floor_up(const VoxelSet& voxels, Eigen::Vector3f& out) {
    std::vector<Sample> s;
    const size_t n = voxels.voxels.size();
    const size_t stride = std::max<size_t>(1, (n + kMaxVoxels - 1) / kMaxVoxels);
    for (size_t i = 0; i < n; i += stride) {
        const SuperVoxel& v = voxels.voxels[i];
        if (v.count >= 2) s.push_back({v.mean, float(stride)});  // by area: far floor counts
    }
    if (s.empty()) return false;
    float total = 0, h = 0;
    for (const Sample& v : s) total += v.w;
    // Coarse, then finer around the best. A floor gathers into one band at one tilt only; a
    // view with little floor (a level sensor low in an office) has no such peak: no estimate.
    const GridBest coarse = search(s, kFloorMaxTiltDeg, 1.f, 0.f, 0.f);
    if (coarse.score < kFloorPeak * coarse.rival || coarse.score < kFloorShare * total)
        return false;
    const GridBest fine = search(s, 1.f, 0.1f, coarse.pitch, coarse.roll);
    Eigen::Vector3f u = up_of(fine.pitch, fine.roll);
    if (floor_score(s, u, &h) < kMinFloorPoints) return false;
    for (int k = 0; k < 2; ++k)
        if (!fit_floor(s, u, h)) return false;
    out = u;
    return true;
}

}  // namespace pt_previous::floor
