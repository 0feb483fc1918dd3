// Track creation/confirmation, GNN or Hungarian update, recover by distance, deletion, ROIs.
#include "persontrack/perception/tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "persontrack/perception/assignment.h"
#include "persontrack/perception/track_revival.h"

namespace persontrack::perception {

namespace {
constexpr float kReferencePeriod = 0.1f;  // the thesis's gates are given at 10 Hz
// Scans since the last person match, hidden ones included: what prediction grows with (the gate
// grows with the missed ones only).
int since_match(const Track& t) { return t.missed + t.coasted; }
// A track unseen for a while is matched where it is predicted or where it was last seen: the
// person may have stood or turned back behind what hid them.
float match_distance(const Track& t, const Object& o, bool last_seen_too) {
    const float d = ground_distance(t.predicted, o.centroid);
    return last_seen_too && since_match(t) > 0 ? std::min(d, ground_distance(t.centre, o.centroid))
                                               : d;
}
// What revival keeps of a confirmed track: deleted now, or `live` (hidden, not deleted).
LostTrack remembered(const Track& t, int scan, bool live) {
    return {t.id, t.centre.head<2>(), kept_height(t), scan, scan - since_match(t), live};
}
}  // namespace

bool near_track(const std::vector<Track>& tracks, const Eigen::Vector3f& c, float radius) {
    return std::any_of(tracks.begin(), tracks.end(),
                       [&](const Track& t) { return ground_distance(t.centre, c) <= radius; });
}

Tracker::Tracker(const TrackerParams& params, float frame_period_s) {
    set_params(params, frame_period_s);
}

void Tracker::set_params(const TrackerParams& params, float frame_period_s) {
    p_ = params;
    period_ = frame_period_s > 0 ? frame_period_s : kReferencePeriod;
}

void Tracker::reset() {
    tracks_.clear();
    lost_.clear();
    scan_ = 0;
}

void Tracker::drop(uint32_t id) {
    tracks_.erase(
        std::remove_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.id == id; }),
        tracks_.end());
}

bool Tracker::eliminated(const Track& t) const {
    if (!t.confirmed) return t.hits + (p_.confirm_window - t.scans) < p_.confirm_hits;
    return t.missed >= p_.max_missed;
}

void Tracker::skip_scans(int n) {
    if (n <= 0 || n >= 32768) return;  // none skipped, or ids went backwards (restart)
    scan_ += n;
    for (Track& t : tracks_) {
        t.scans += n;
        t.missed += n;
        t.coasting = false;
    }
    delete_eliminated();
}

void Tracker::delete_eliminated() {
    forget_lost(lost_, scan_, period_, p_);
    for (const Track& t : tracks_)
        if (t.confirmed && p_.revive_s > 0 && eliminated(t) && walked(t))
            lost_.push_back(remembered(t, scan_, /*live=*/false));
    tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                                 [&](const Track& t) { return eliminated(t); }),
                  tracks_.end());
}

void Tracker::revive_confirmed(const std::vector<uint32_t>& confirmed_now,
                               std::vector<uint32_t>* object_track) {
    if (confirmed_now.empty() || p_.revive_s <= 0) return;
    auto is_new = [&](uint32_t id) {
        return std::find(confirmed_now.begin(), confirmed_now.end(), id) != confirmed_now.end();
    };
    // Lost tracks, then live ones unseen for revive_stale_s: a hidden track left standing where
    // the person vanished is as good as lost once someone of its height turns up near it.
    std::vector<LostTrack> candidates = lost_;
    const int stale = p_.revive_stale_s > 0 ? int(std::ceil(p_.revive_stale_s / period_)) : 0;
    for (const Track& t : tracks_)
        if (stale > 0 && t.confirmed && !is_new(t.id) && since_match(t) >= stale && walked(t))
            candidates.push_back(remembered(t, scan_, /*live=*/true));
    if (candidates.empty()) return;
    std::vector<size_t> which;
    for (size_t i = 0; i < tracks_.size(); ++i)
        if (is_new(tracks_[i].id)) which.push_back(i);
    std::vector<std::pair<uint32_t, uint32_t>> renames;  // new track id -> id it continues
    std::vector<uint32_t> taken_over;                    // live stale tracks it replaces
    std::vector<size_t> used_lost;
    for (const Revival& r : revivals(candidates, tracks_, which, scan_, period_, p_)) {
        renames.push_back({tracks_[r.track].id, candidates[r.lost].id});
        if (candidates[r.lost].live)
            taken_over.push_back(candidates[r.lost].id);
        else
            used_lost.push_back(r.lost);  // the same index in lost_, which comes first
    }
    for (uint32_t id : taken_over) drop(id);
    for (const auto& [from, to] : renames) {
        for (Track& t : tracks_)
            if (t.id == from) t.id = to;
        if (object_track) std::replace(object_track->begin(), object_track->end(), from, to);
    }
    std::sort(used_lost.rbegin(), used_lost.rend());
    for (size_t li : used_lost) lost_.erase(lost_.begin() + std::ptrdiff_t(li));
}

float Tracker::gate_for(const Track& t) const {
    float g = p_.gate_m * period_ / kReferencePeriod;
    // Scans hidden behind something do not widen it: the person is still behind it, and a wide
    // gate there takes whoever walks past the occluder.
    if (p_.gate_grows_with_missed) g *= float(std::min(t.missed + 1, 3));
    return g;
}

int Tracker::extrapolated_scans(const Track& t) const {
    // A person unseen for long has stopped or turned as likely as walked on: extrapolate no
    // further than max_extrapolate_s.
    const int steps = since_match(t) + 1;
    if (p_.max_extrapolate_s <= 0) return steps;
    return std::min(steps, std::max(1, int(std::lround(p_.max_extrapolate_s / period_))));
}

bool Tracker::extrapolating(const Track& t) const {
    return extrapolated_scans(t) == since_match(t) + 1;
}

Eigen::Vector2f Tracker::velocity_per_scan(const Track& t) const {
    if (p_.prediction == Prediction::Kalman) return t.kf_x.tail<2>() * period_;
    if (p_.prediction == Prediction::History && t.history.size() >= 3) {
        // Least-squares line through the kept centres against their scan numbers.
        double st = 0, stt = 0, n = 0;
        Eigen::Vector2d sp(0, 0), stp(0, 0);
        for (const auto& r : t.history) {
            const double s = r.scan;
            st += s;
            stt += s * s;
            sp += r.centre.head<2>().cast<double>();
            stp += s * r.centre.head<2>().cast<double>();
            n += 1;
        }
        const double den = n * stt - st * st;
        if (den > 1e-9) return ((n * stp - st * sp) / den).cast<float>();
    }
    return t.shift;
}

void Tracker::predict(Track& t) {
    if (p_.prediction == Prediction::Kalman) {
        // Constant-velocity model: x += v dt, with white-acceleration process noise.
        const float dt = period_;
        Eigen::Matrix4f f = Eigen::Matrix4f::Identity();
        // Past max_extrapolate_s unseen the position holds; the uncertainty still grows.
        if (extrapolating(t)) f(0, 2) = f(1, 3) = dt;
        const float q = p_.kalman_accel * p_.kalman_accel;
        Eigen::Matrix4f qm = Eigen::Matrix4f::Zero();
        const float dt2 = dt * dt, dt3 = dt2 * dt / 2, dt4 = dt2 * dt2 / 4;
        qm(0, 0) = qm(1, 1) = dt4 * q;
        qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = dt3 * q;
        qm(2, 2) = qm(3, 3) = dt2 * q;
        t.kf_x = f * t.kf_x;
        t.kf_p = f * t.kf_p * f.transpose() + qm;
        t.predicted = Eigen::Vector3f(t.kf_x(0), t.kf_x(1), t.centre.z());
        return;
    }
    // The shift since the last person match, once per scan missed since then (4.5.1).
    const Eigen::Vector2f v = velocity_per_scan(t);
    t.predicted = t.centre;
    t.predicted.head<2>() += v * float(extrapolated_scans(t));
}

void Tracker::person_update(Track& t, const Object& o) {
    const int steps = since_match(t) + 1;
    t.shift = (o.centroid.head<2>() - t.centre.head<2>()) / float(steps);
    t.centre = o.centroid;
    t.dims = Eigen::Vector3f(o.width, o.length, o.height);
    t.points = o.points;
    t.missed = 0;
    t.coasted = 0;
    t.coasting = false;
    ++t.hits;
    if (p_.prediction == Prediction::Kalman) {
        const float r = p_.kalman_meas * p_.kalman_meas;
        Eigen::Matrix<float, 2, 4> h = Eigen::Matrix<float, 2, 4>::Zero();
        h(0, 0) = h(1, 1) = 1;
        const Eigen::Matrix2f s = h * t.kf_p * h.transpose() + Eigen::Matrix2f::Identity() * r;
        const Eigen::Matrix<float, 4, 2> k = t.kf_p * h.transpose() * s.inverse();
        t.kf_x += k * (o.centroid.head<2>() - t.kf_x.head<2>());
        t.kf_p = (Eigen::Matrix4f::Identity() - k * h) * t.kf_p;
    }
    TrackRecord rec;
    rec.centre = t.centre;
    rec.dims = t.dims;
    rec.shift = t.shift;
    rec.scan = scan_;
    t.history.push_back(rec);
    while (int(t.history.size()) > std::max(p_.history, 1)) t.history.pop_front();
}

void Tracker::recover_update(Track& t, const Object& o) {
    // As written, recovery neither resets the attempts nor moves the centre (4.5.1).
    t.coasting = false;
    if (!p_.recover_updates_centre) return;
    const float a = 0.5f;  // recovered objects are less trusted than person matches
    const Eigen::Vector3f c = t.centre + a * (o.centroid - t.centre);
    const int steps = since_match(t) + 1;
    t.shift = (c.head<2>() - t.centre.head<2>()) / float(steps) * 0.5f + t.shift * 0.5f;
    t.centre = c;
    t.missed = 0;
    t.coasted = 0;
    if (p_.prediction == Prediction::Kalman) {
        const float r = 4 * p_.kalman_meas * p_.kalman_meas;
        Eigen::Matrix<float, 2, 4> h = Eigen::Matrix<float, 2, 4>::Zero();
        h(0, 0) = h(1, 1) = 1;
        const Eigen::Matrix2f s = h * t.kf_p * h.transpose() + Eigen::Matrix2f::Identity() * r;
        const Eigen::Matrix<float, 4, 2> k = t.kf_p * h.transpose() * s.inverse();
        t.kf_x += k * (o.centroid.head<2>() - t.kf_x.head<2>());
        t.kf_p = (Eigen::Matrix4f::Identity() - k * h) * t.kf_p;
    }
}

bool Tracker::loosely_person(const Object& o) const {
    // Alg. 3 line 6: not wall-like by normals, and within looser size bounds.
    return o.votes.normals >= 0 && o.points >= p_.recover_min_points &&
           o.height <= p_.recover_max_height && o.height >= p_.recover_min_height &&
           o.width <= p_.recover_max_width && o.length <= p_.recover_max_length;
}

// One scan's bookkeeping, passed between the steps of update().
struct Tracker::ScanMatch {
    std::vector<int> persons;             // indices of the person objects
    std::vector<char> used;               // per object: taken by a track
    std::vector<char> matched;            // per track (before creation): person-matched
    std::vector<uint32_t> confirmed_now;  // ids, to revive lost tracks once all are updated
    std::vector<uint32_t>* object_track = nullptr;

    void take(size_t object, uint32_t id) {
        used[object] = 1;
        if (object_track) (*object_track)[object] = id;
    }
};

void Tracker::update(const std::vector<Object>& objects, const OcclusionQuery& occluded,
                     std::vector<uint32_t>* object_track) {
    ++scan_;
    if (object_track) object_track->assign(objects.size(), 0);
    for (auto& t : tracks_) {
        ++t.scans;
        predict(t);
    }
    ScanMatch m;
    m.object_track = object_track;
    m.used.assign(objects.size(), 0);
    m.matched.assign(tracks_.size(), 0);
    for (size_t i = 0; i < objects.size(); ++i)
        if (objects[i].person) m.persons.push_back(int(i));
    update_matched(objects, assign(costs(objects, m.persons)), m);  // GNN / Hungarian
    for (size_t a = 0; a < m.matched.size(); ++a) {
        Track& t = tracks_[a];
        if (m.matched[a] || recover(t, objects, m)) continue;  // recover by distance (Alg. 3)
        coast_or_miss(t, occluded);
    }
    delete_eliminated();  // unconfirmed tracks that can no longer reach the threshold, lost ones
    create_tracks(objects, m);
    revive_confirmed(m.confirmed_now, object_track);
}

Tracker::Costs Tracker::costs(const std::vector<Object>& objects,
                              const std::vector<int>& persons) const {
    // Person objects against predicted positions, gated per track.
    Costs c;
    c.rows = int(tracks_.size());
    c.cols = int(persons.size());
    c.cost.assign(size_t(c.rows) * c.cols, std::numeric_limits<float>::infinity());
    for (int a = 0; a < c.rows; ++a) {
        const float g = gate_for(tracks_[size_t(a)]);
        c.max_gate = std::max(c.max_gate, g);
        for (int b = 0; b < c.cols; ++b) {
            const float d =
                match_distance(tracks_[size_t(a)], objects[size_t(persons[b])], p_.match_last_seen);
            if (d <= g) c.cost[size_t(a) * c.cols + b] = d;
        }
    }
    return c;
}

std::vector<int> Tracker::assign(const Costs& c) const {
    return p_.assignment == Assignment::Hungarian
               ? assign_hungarian(c.cost, c.rows, c.cols, c.max_gate)
               : assign_greedy(c.cost, c.rows, c.cols, c.max_gate);
}

void Tracker::confirm_if_due(Track& t, ScanMatch& m) const {
    if (t.confirmed || t.hits < p_.confirm_hits) return;
    t.confirmed = true;
    m.confirmed_now.push_back(t.id);
}

void Tracker::update_matched(const std::vector<Object>& objects, const std::vector<int>& match,
                             ScanMatch& m) {
    for (size_t a = 0; a < match.size(); ++a) {
        if (match[a] < 0) continue;
        const int oi = m.persons[size_t(match[a])];
        Track& t = tracks_[a];
        person_update(t, objects[size_t(oi)]);
        confirm_if_due(t, m);
        m.take(size_t(oi), t.id);
        m.matched[a] = 1;
    }
}

bool Tracker::recover(Track& t, const std::vector<Object>& objects, ScanMatch& m) {
    if (!t.confirmed) return false;
    const float rgate = p_.recover_gate_m * period_ / kReferencePeriod;
    int best = -1;
    float best_d = rgate;
    for (size_t i = 0; i < objects.size(); ++i) {
        if (m.used[i] || !loosely_person(objects[i])) continue;
        const float d = ground_distance(t.predicted, objects[i].centroid);
        if (d <= best_d) {
            best_d = d;
            best = int(i);
        }
    }
    if (best < 0) return false;
    recover_update(t, objects[size_t(best)]);
    m.take(size_t(best), t.id);
    return true;
}

void Tracker::coast_or_miss(Track& t, const OcclusionQuery& occluded) const {
    // Occlusion-aware coasting: a hidden track does not use up its attempts.
    if (p_.coast_occluded && t.confirmed && t.coasted < p_.max_coast && occluded &&
        occluded(t.predicted)) {
        t.coasting = true;
        ++t.coasted;
        return;
    }
    t.coasting = false;
    ++t.missed;
}

void Tracker::create_tracks(const std::vector<Object>& objects, ScanMatch& m) {
    // A person object no track took (and no track already sits on) starts a track.
    for (int oi : m.persons) {
        if (m.used[size_t(oi)]) continue;
        const Object& o = objects[size_t(oi)];
        const bool taken = std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) {
            return ground_distance(t.centre, o.centroid) <= gate_for(t);
        });
        if (taken) continue;
        Track t;
        t.id = t.birth_id = next_id_++;
        t.scans = 1;
        t.centre = o.centroid;
        t.predicted = o.centroid;
        t.kf_x = Eigen::Vector4f(o.centroid.x(), o.centroid.y(), 0, 0);
        t.kf_p = Eigen::Vector4f(0.05f, 0.05f, 1.0f, 1.0f).asDiagonal();
        person_update(t, o);
        t.shift.setZero();
        t.history.back().shift.setZero();
        confirm_if_due(t, m);
        if (m.object_track) (*m.object_track)[size_t(oi)] = t.id;
        tracks_.push_back(std::move(t));
    }
}

std::vector<RoiSphere> Tracker::predicted_rois() const {
    std::vector<RoiSphere> rois;
    rois.reserve(tracks_.size());
    for (const auto& t : tracks_) {
        RoiSphere s;
        s.radius = p_.roi_radius_m;
        if (p_.prediction == Prediction::Kalman) {
            const float dt = extrapolating(t) ? period_ : 0.f;
            s.centre = Eigen::Vector3f(t.kf_x(0) + t.kf_x(2) * dt, t.kf_x(1) + t.kf_x(3) * dt,
                                       t.centre.z());
        } else {
            s.centre = t.centre;
            s.centre.head<2>() += velocity_per_scan(t) * float(extrapolated_scans(t));
        }
        rois.push_back(s);
    }
    return rois;
}

TrackOutput Tracker::to_output(const Track& t) const {
    TrackOutput o;
    o.id = t.id;
    const bool unseen = t.coasting || (p_.report_missed >= 0 && since_match(t) > p_.report_missed);
    o.state = !t.confirmed ? TrackState::Tentative
                           : (unseen ? TrackState::Coasting : TrackState::Confirmed);
    Eigen::Vector2f pos = t.centre.head<2>();
    if (p_.report_predicted && since_match(t) > 0) pos = t.predicted.head<2>();
    Eigen::Vector2f vel = velocity_per_scan(t) / period_;
    if (p_.prediction == Prediction::Kalman) {
        pos = t.kf_x.head<2>();
        vel = t.kf_x.tail<2>();
    }
    o.x = pos.x();
    o.y = pos.y();
    o.z = t.centre.z();
    o.vx = vel.x();
    o.vy = vel.y();
    o.width = t.dims.x();
    o.length = t.dims.y();
    o.height = t.dims.z();
    o.points = t.points;
    o.age = t.scans - 1;
    o.missed = t.missed;
    return o;
}

void Tracker::outputs(std::vector<TrackOutput>& reported,
                      std::vector<TrackOutput>* tentative) const {
    reported.clear();
    if (tentative) tentative->clear();
    for (const auto& t : tracks_) {
        if (t.confirmed)
            reported.push_back(to_output(t));
        else if (tentative)
            tentative->push_back(to_output(t));
    }
}

}  // namespace persontrack::perception
