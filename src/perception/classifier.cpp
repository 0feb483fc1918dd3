// The three weak voters and the weighted vote count.
#include "persontrack/perception/classifier.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace persontrack::perception {

namespace {
constexpr float kPi = 3.14159265358979f;
float wrap(float a) {
    while (a > kPi) a -= 2 * kPi;
    while (a < -kPi) a += 2 * kPi;
    return a;
}
}  // namespace

int shape_vote(const Object& o, const ClassifierParams& p) {
    const bool fits = o.points >= p.min_points && o.height >= p.min_height &&
                      o.height <= p.max_height && o.width <= p.max_width &&
                      o.length <= p.max_length && o.width <= p.max_aspect * o.height;
    return fits ? +1 : -1;
}

int normals_vote(const Object& o, const VoxelSet& set, const ClassifierParams& p, float* share) {
    // Axes to measure along: the sensor's x/y (paper) or the object's dominant horizontal normal.
    Eigen::Vector2f ax(1, 0), ay(0, 1);
    if (p.normals_rotation_invariant) {
        Eigen::Matrix2f m = Eigen::Matrix2f::Zero();
        for (int vi : o.voxels) {
            const Eigen::Vector3f& n = set.voxels[size_t(vi)].normal;
            m.noalias() += n.head<2>() * n.head<2>().transpose();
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
    const float s = (used == 0 || total <= 0) ? 0.f : float(std::max(sx, sy) / total);
    if (share) *share = s;
    return s > p.normals_share ? -1 : 0;
}

bool in_shadow_of(const Object& o, const Object& occ, const ClassifierParams& p) {
    if (o.range_min <= occ.range_max) return false;  // not behind it
    const float margin = p.shadow_margin_deg * kPi / 180.f;
    const float d = wrap(o.az_centre - occ.az_centre);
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
              bool occluders_must_be_persons) {
    for (auto& o : objects) {
        o.votes = Votes{};
        o.votes.shape = shape_vote(o, p);
        o.votes.normals = normals_vote(o, set, p, &o.votes.normal_share);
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
        occluder[j] = (!occluders_must_be_persons || objects[j].person) &&
                      objects[j].points >= p.min_points;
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
