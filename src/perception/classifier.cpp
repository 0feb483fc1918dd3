// The three weak voters and the weighted vote count.
#include "persontrack/perception/classifier.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "persontrack/numeric.h"
#include "persontrack/perception/scan_geometry.h"

namespace persontrack::perception {

namespace {
// A box corner shows two faces of at least 4 voxels each; fewer voxels at right angles are as
// likely a narrow body's front and side (a person half hidden by a door jamb).
constexpr int kMinCornerVoxels = 8;
}  // namespace

namespace {
float at_azimuth(const std::vector<float>& by_az, float fallback, float azimuth) {
    if (by_az.empty()) return fallback;
    const int n = int(by_az.size());
    const int bin = int(std::floor((azimuth + kPi<float>) / (2 * kPi<float>)*n));
    return by_az[size_t(std::clamp(bin, 0, n - 1))];
}
}  // namespace

float GroundContext::lowest_elevation_at(float azimuth) const {
    return at_azimuth(lowest_elevation_by_az, lowest_elevation, azimuth);
}

float GroundContext::highest_elevation_at(float azimuth) const {
    return at_azimuth(highest_elevation_by_az, highest_elevation, azimuth);
}

float clipped_min_height(const Object& o, const ClassifierParams& p, const GroundContext& g) {
    const float fixed = std::min(p.min_height, p.min_height_clipped);
    if (std::isnan(g.floor_z)) return fixed;
    const float d = o.centroid.head<2>().norm();
    const float az = std::atan2(o.centroid.y(), o.centroid.x());
    const float lo = std::max(g.floor_z, d * std::tan(g.lowest_elevation_at(az)));
    const float hi = std::min(g.floor_z + p.min_height, d * std::tan(g.highest_elevation_at(az)));
    return std::clamp(hi - lo, std::min(p.min_height_visible, fixed), fixed);
}

int shape_vote(const Object& o, const ClassifierParams& p, const GroundContext& g) {
    // An object reaching the lowest or highest beam is cut off by the field of view. Rows are
    // exact; elevations seen from the sensor frame's origin are off by the lidar's mount height.
    const bool clipped = g.rows > 0 ? (o.row_min <= 0 || o.row_max >= g.rows - 1)
                                    : (o.el_min <= g.lowest_elevation + g.beam_step * 0.5f ||
                                       o.el_max >= g.highest_elevation - g.beam_step * 0.5f);
    const float gap = p.height_slack_beams * g.beam_step * o.centroid.head<2>().norm();
    const float min_h =
        clipped ? clipped_min_height(o, p, g)
                : std::max(p.min_height - gap, std::min(p.min_height, p.min_height_clipped));
    bool fits = o.points >= p.min_points && o.height >= min_h && o.height <= p.max_height &&
                o.width <= p.max_width && o.length <= p.max_length &&
                o.width <= p.max_aspect * o.height;
    if (fits && p.max_floor_gap > 0 && !std::isnan(g.floor_z)) {
        // The floor nearer than the lowest beam reaches is hidden: close persons look cut off.
        const float dh = o.centroid.head<2>().norm() - 0.5f * o.length;
        const float low = g.lowest_elevation_at(std::atan2(o.centroid.y(), o.centroid.x()));
        const float visible = std::max(g.floor_z, dh * std::tan(low));
        fits = o.min.z() <= visible + p.max_floor_gap;
    }
    return fits ? +1 : -1;
}

// RMS distance of the voxel means (weighted by points) from their best-fit plane.
float plane_rms_of(const Object& o, const VoxelSet& set) {
    Eigen::Vector3d m(0, 0, 0);
    double w = 0;
    for (int vi : o.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        m += v.mean.cast<double>() * v.count;
        w += v.count;
    }
    if (w <= 0) return 0.f;
    m /= w;
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (int vi : o.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        const Eigen::Vector3d d = v.mean.cast<double>() - m;
        c += d * d.transpose() * v.count;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c / w);
    return float(std::sqrt(std::max(0.0, es.eigenvalues()(0))));
}

int normals_vote(const Object& o, const VoxelSet& set, const ClassifierParams& p, float* share,
                 float* plane_rms) {
    // Axes to measure along: the sensor's x/y (paper) or the object's dominant horizontal normal.
    Eigen::Vector2f ax(1, 0), ay(0, 1);
    double c4 = 0, s4 = 0, wsum = 0;  // 4-fold angle moments: perpendicular faces agree
    if (p.normals_rotation_invariant) {
        Eigen::Matrix2f m = Eigen::Matrix2f::Zero();
        for (int vi : o.voxels) {
            const Eigen::Vector3f& n = set.voxels[size_t(vi)].normal;
            m.noalias() += n.head<2>() * n.head<2>().transpose();
            const float h = n.head<2>().norm();
            if (h < 0.7f) continue;
            const float a = 4 * std::atan2(n.y(), n.x());
            c4 += h * std::cos(a);
            s4 += h * std::sin(a);
            wsum += h;
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> es(m);
        ax = es.eigenvectors().col(1);
        ay = es.eigenvectors().col(0);
    }
    double sx = 0, sy = 0, sz = 0;
    int used = 0;
    for (int vi : o.voxels) {
        const Eigen::Vector3f& n = set.voxels[size_t(vi)].normal;
        if (n.squaredNorm() < 0.5f) continue;  // voxel without a normal
        sx += std::fabs(n.head<2>().dot(ax));
        sy += std::fabs(n.head<2>().dot(ay));
        sz += std::fabs(n.z());
        ++used;
    }
    const double total = sx + sy + sz;
    float s = (used == 0 || total <= 0) ? 0.f : float(std::max(sx, sy) / total);
    const float rms = plane_rms_of(o, set);
    if (plane_rms) *plane_rms = rms;
    // Persons seen from one side also show normals facing the sensor; a wall is also flat.
    const bool flat = (p.wall_plane_rms <= 0 || rms <= p.wall_plane_rms) &&
                      (p.wall_flatness <= 0 || rms <= p.wall_flatness * std::max(o.width, 0.1f));
    if (p.normals_rotation_invariant && !flat) s = std::min(s, p.normals_share);
    // A box seen across a corner shows two perpendicular walls: as wall-like as one wall.
    if (p.normals_rotation_invariant && used >= kMinCornerVoxels && wsum > 0.7 * used) {
        const float box = float(std::hypot(c4, s4) / wsum);
        s = std::max(s, box * float(wsum / total));
    }
    if (share) *share = s;
    return s > p.normals_share ? -1 : 0;
}

bool in_shadow_of(const Object& o, const Object& occ, const ClassifierParams& p) {
    if (o.range_min <= occ.range_max) return false;  // not behind it
    const float margin = p.shadow_margin_deg * kPi<float> / 180.f;
    const float d = wrap_angle(o.az_centre - occ.az_centre);
    const float o_lo = d - o.az_half, o_hi = d + o.az_half;
    const float s_lo = -occ.az_half - margin, s_hi = occ.az_half + margin;
    const float overlap = std::min(o_hi, s_hi) - std::max(o_lo, s_lo);
    if (overlap <= 0) return false;
    const float span = std::max(o_hi - o_lo, 1e-4f);
    // The occluder hides everything below its top edge, down to the floor.
    if (o.el_min > occ.el_max + margin) return false;
    return overlap / span >= p.shadow_overlap;
}

void classify(std::vector<Object>& objects, const VoxelSet& set, const ClassifierParams& p,
              bool occluders_must_be_persons, const GroundContext& ground) {
    for (auto& o : objects) {
        o.votes = Votes{};
        o.votes.shape = shape_vote(o, p, ground);
        o.votes.normals = normals_vote(o, set, p, &o.votes.normal_share, &o.votes.plane_rms);
    }
    auto tally = [&](Object& o) {
        Votes& v = o.votes;
        v.person_score = v.background_score = 0;
        auto add = [&](int vote, float weight) {
            if (vote > 0) v.person_score += weight;
            if (vote < 0) v.background_score += weight;
        };
        add(v.shape, p.shape_weight);
        add(v.normals, p.normals_weight);
        add(v.shadow, p.shadow_weight);
        o.person = v.person_score > v.background_score;
    };
    for (auto& o : objects) tally(o);
    if (!p.shadow) return;
    // Only objects still in the running for "person" are checked (4.4.4).
    std::vector<char> occluder(objects.size());
    for (size_t j = 0; j < objects.size(); ++j)
        occluder[j] =
            (!occluders_must_be_persons || objects[j].person) && objects[j].points >= p.min_points;
    for (size_t i = 0; i < objects.size(); ++i) {
        Object& o = objects[i];
        if (o.votes.person_score < o.votes.background_score) continue;
        for (size_t j = 0; j < objects.size(); ++j) {
            if (j == i || !occluder[j]) continue;
            if (in_shadow_of(o, objects[j], p)) {
                o.votes.shadow = -1;
                break;
            }
        }
        tally(o);
    }
}

}  // namespace persontrack::perception
