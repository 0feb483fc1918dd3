// Background voxels become per-pixel range intervals, so each new point is tested in O(1).
#include "persontrack/perception/background_model.h"

#include <algorithm>
#include <cmath>

#include "persontrack/perception/background_scan.h"
#include "persontrack/perception/person_column.h"

namespace persontrack::perception {

namespace {
constexpr float kSlabMargin = 0.02f;  // m beyond a floor voxel's own points: range noise
}  // namespace

void BackgroundModel::clear() {
    voxels_.clear();
    slots_.clear();
    owner_.clear();
    owner_range_.clear();
    through_.clear();
    seen_.clear();
    streak_.clear();
    seeds_.clear();
    dir_x_.clear();
    dir_y_.clear();
    dir_z_.clear();
    live_ = 0;
    w_ = h_ = 0;
}

void BackgroundModel::add(const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& set,
                          const std::vector<int>& which, const BackgroundParams& bp,
                          const VoxelParams& vp) {
    const size_t n = size_t(scan.w) * scan.h;
    if (owner_.size() != n) {
        owner_.assign(n, -1);
        owner_range_.assign(n, 0.f);
        w_ = scan.w;
        h_ = scan.h;
        dir_x_ = scan.dir_x;
        dir_y_ = scan.dir_y;
        dir_z_ = scan.dir_z;
    }
    for (int i : which) {
        const SuperVoxel& v = set.voxels[size_t(i)];
        const int id = int(voxels_.size());
        BackgroundVoxel b;
        b.centre = v.centre;
        b.ground = v.ground;
        for (int k = 0; k < v.count; ++k) {
            const int p = set.members[size_t(v.first + k)];
            // In the cover's terms (range along the unit ray, no beam origin offset), so that
            // every point the voxel was made of lies in its slab.
            const float ray_z = scan.range_m[p] * scan.dir_z[p];
            b.z_reach = std::max(b.z_reach, std::fabs(ray_z - v.centre.z()));
            if (owner_[p] >= 0) continue;  // keep the first surface seen on a pixel
            owner_[p] = id;
            owner_range_[p] = scan.range_m[p];
            ++b.pixels;
        }
        voxels_.push_back(b);
        seeds_.push_back(v.seed);
        ++live_;
    }
    if (slots_.size() != n) slots_.assign(n, RangeSlot{});
    floor_cover_ = bp.floor_cover_m;
    const float rho = bp.radius_factor * vp.radius;
    for (size_t i = voxels_.size() - which.size(); i < voxels_.size(); ++i)
        cover(geom, i, rho, nullptr);
    through_.assign(voxels_.size(), 0);
    count_owned();
    streak_.resize(voxels_.size(), 0);
}

// A voxel's pixels only change when voxels join or retire: counted then, not every scan.
void BackgroundModel::count_owned() {
    seen_.assign(voxels_.size(), 0);
    for (const int32_t v : owner_)
        if (v >= 0) ++seen_[size_t(v)];
}

void BackgroundModel::cover(const ScanGeometry& geom, size_t i, float rho,
                            const std::vector<uint8_t>* mark) {
    const BackgroundVoxel& b = voxels_[i];
    // A floor voxel's sphere would swallow the lower rho of every person standing on it (at
    // 10-12 m most of a sparse person's legs); its slab still holds every point it was made of.
    const float band = std::max(floor_cover_, b.z_reach + kSlabMargin);
    const bool slab = b.ground && geom.levelled && floor_cover_ > 0 && band < rho;
    CoverVoxel v;
    v.centre = b.centre;
    v.seed = seeds_[i];
    v.slab_band = slab ? band : 0.f;
    cover_voxel(geom, {dir_x_.data(), dir_y_.data(), dir_z_.data()}, v, rho,
                mark ? mark->data() : nullptr, slots_.data());
}

void BackgroundModel::rebuild(const ScanGeometry& geom, const BackgroundParams& bp,
                              const VoxelParams& vp) {
    floor_cover_ = bp.floor_cover_m;
    slots_.assign(size_t(geom.w) * geom.h, RangeSlot{});
    if (owner_.empty()) return;
    const float rho = bp.radius_factor * vp.radius;
    for (size_t i = 0; i < voxels_.size(); ++i)
        if (!voxels_[i].retired) cover(geom, i, rho, nullptr);
}

void BackgroundModel::rebuild_around(const ScanGeometry& geom, const std::vector<size_t>& changed,
                                     float rho) {
    // Mark the windows of the changed voxels, clear them, and re-cover them from live voxels
    // whose own windows can reach them (centres within 2 rho plus the angular slack).
    std::vector<uint8_t> mark(slots_.size(), 0);
    std::vector<size_t> touched;
    for (size_t i : changed) {
        const BackgroundVoxel& b = voxels_[i];
        const float dist = b.centre.norm();
        const float half = cone_half_angle(rho, dist);
        const float el = geom.elevation_of(b.centre);
        int r0, r1;
        geom.rows_within(el, half, r0, r1);
        const int col = seeds_[i] % geom.w;
        const int hc = geom.col_half_window(half, el);
        for (int r = r0; r <= r1; ++r)
            for (int dc = -hc; dc <= hc; ++dc) {
                const int c = ((col + dc) % geom.w + geom.w) % geom.w;
                const size_t p = size_t(r) * geom.w + c;
                if (!mark[p]) {
                    mark[p] = 1;
                    slots_[p] = RangeSlot{};
                }
            }
    }
    for (size_t j = 0; j < voxels_.size(); ++j) {
        if (voxels_[j].retired) continue;
        bool near = false;
        for (size_t i : changed) {
            // Windows are angular: compare directions, scaled by the nearer distance.
            const Eigen::Vector3f& a = voxels_[j].centre;
            const Eigen::Vector3f& b = voxels_[i].centre;
            const float da = a.norm(), db = b.norm();
            if (da <= 0 || db <= 0) {
                near = true;
                break;
            }
            const float ang = std::acos(std::clamp(a.dot(b) / (da * db), -1.f, 1.f));
            if (ang <= cone_half_angle(rho, da) + cone_half_angle(rho, db) + 0.02f) {
                near = true;
                break;
            }
        }
        if (near) cover(geom, j, rho, &mark);
    }
}

int BackgroundModel::retire_see_through(const ScanPoints& scan, const ScanGeometry& geom,
                                        const BackgroundParams& bp, const VoxelParams& vp) {
    if (owner_.size() != size_t(scan.w) * scan.h) return 0;
    std::fill(through_.begin(), through_.end(), 0);
    const size_t n = owner_.size();
    count_see_through(scan.range_m.data(), owner_.data(), owner_range_.data(), n,
                      bp.see_through_margin, through_.data());
    int retired = 0;
    std::vector<size_t> newly_retired;
    for (size_t v = 0; v < voxels_.size(); ++v) {
        BackgroundVoxel& b = voxels_[v];
        if (b.retired || seen_[v] < 3) continue;
        if (through_[v] > bp.see_through_share * seen_[v]) {
            if (++streak_[v] >= bp.retire_scans) {
                b.retired = true;
                newly_retired.push_back(v);
                --live_;
                ++retired;
            }
        } else {
            streak_[v] = 0;
        }
    }
    if (retired > 0) {
        // Pixels of retired voxels no longer describe a background surface.
        for (size_t p = 0; p < n; ++p)
            if (owner_[p] >= 0 && voxels_[size_t(owner_[p])].retired) {
                owner_[p] = -1;
                owner_range_[p] = 0.f;
            }
        count_owned();
        rebuild_around(geom, newly_retired, bp.radius_factor * vp.radius);
    }
    return retired;
}

AdaptiveBackground::AdaptiveBackground(const BackgroundParams& bp, const VoxelParams& vp,
                                       float track_radius_m, float frame_period_s)
    : bp_(bp), vp_(vp), track_radius_m_(track_radius_m), frame_period_s_(frame_period_s) {}

void AdaptiveBackground::set_params(const BackgroundParams& bp, const VoxelParams& vp,
                                    float track_radius_m, float frame_period_s) {
    // The model's voxels no longer fit the method: build it again.
    const bool rebuild = bp.radius_factor != bp_.radius_factor || vp.radius != vp_.radius;
    bp_ = bp;
    vp_ = vp;
    track_radius_m_ = track_radius_m;
    frame_period_s_ = frame_period_s;
    if (rebuild && phase_ != Phase::Create) {
        phase_ = Phase::Create;
        model_.clear();
    }
}

void AdaptiveBackground::forget() {
    phase_ = Phase::Create;
    model_.clear();
    track_origins_.clear();
    prev_range_.clear();
    static_scans_.clear();
    clear_shadow();
}

void AdaptiveBackground::clear_shadow() {
    shadow_range_.clear();
    shadow_seen_.clear();
    covered_scans_.clear();
    shadow_pixels_.clear();
}

void AdaptiveBackground::create(const ScanPoints& scan, const ScanGeometry& geom,
                                const VoxelSet& voxels, const std::vector<Object>& objects) {
    model_.clear();
    person_memory_.clear();
    clear_shadow();
    add_non_person_voxels(scan, geom, voxels, objects, nullptr);
    calibration_left_ = bp_.calibration_scans;
    phase_ = calibration_left_ > 0 ? Phase::Calibrate : Phase::Ready;
}

void AdaptiveBackground::calibrate(const ScanPoints& scan, const ScanGeometry& geom,
                                   const VoxelSet& voxels, const std::vector<Object>& objects,
                                   const std::vector<Track>& tracks) {
    if (phase_ != Phase::Calibrate) return;
    add_non_person_voxels(scan, geom, voxels, objects, &tracks);
    if (--calibration_left_ <= 0) phase_ = Phase::Ready;
}

namespace {

// A person's sparse fragments (its edges, a limb thinned by dropouts on dark cloth) belong to no
// object; in the model each would make that person's rays static wherever it walks next.
void keep_out_sparse_near(const VoxelSet& voxels, const std::vector<Object>& objects,
                          const std::vector<int>& out_objects, float near,
                          std::vector<char>& keep_out) {
    for (size_t i = 0; i < voxels.voxels.size(); ++i) {
        const SuperVoxel& v = voxels.voxels[i];
        if (keep_out[i] || !v.sparse) continue;
        keep_out[i] = std::any_of(out_objects.begin(), out_objects.end(), [&](int k) {
            return ground_distance(objects[size_t(k)].centroid, v.centre) <= near;
        });
    }
}

}  // namespace

void AdaptiveBackground::add_non_person_voxels(const ScanPoints& scan, const ScanGeometry& geom,
                                               const VoxelSet& voxels,
                                               const std::vector<Object>& objects,
                                               const std::vector<Track>* near_tracks) {
    const float near = track_radius_m_;
    auto remembered_person = [&](const Eigen::Vector3f& c) {
        // A person misclassified in one calibration scan is still a person.
        return std::any_of(person_memory_.begin(), person_memory_.end(),
                           [&](const Eigen::Vector3f& m) { return ground_distance(m, c) <= near; });
    };
    std::vector<int> out_objects;
    for (size_t i = 0; i < objects.size(); ++i) {
        const Object& o = objects[i];
        const bool out_of_model =
            o.person || (near_tracks && (near_track(*near_tracks, o.centroid, near) ||
                                         remembered_person(o.centroid)));
        if (out_of_model) out_objects.push_back(int(i));
    }
    std::vector<char> keep_out;
    keep_out_person_columns(voxels, objects, out_objects, column_rho(), keep_out);
    keep_out_sparse_near(voxels, objects, out_objects, near, keep_out);
    for (const auto& o : objects)
        if (o.person) person_memory_.push_back(o.centroid);
    std::vector<int> which;
    for (size_t i = 0; i < voxels.voxels.size(); ++i)
        if (!keep_out[i]) which.push_back(int(i));
    note_shadow(scan, voxels, keep_out);
    model_.add(scan, geom, voxels, which, bp_, vp_);
}

void AdaptiveBackground::note_shadow(const ScanPoints& scan, const VoxelSet& voxels,
                                     const std::vector<char>& keep_out) {
    const size_t n = size_t(scan.w) * scan.h;
    if (shadow_range_.size() != n) {
        clear_shadow();
        shadow_range_.assign(n, 0.f);
        shadow_seen_.assign(n, 0.f);
        covered_scans_.assign(n, 0);
    }
    for (size_t i = 0; i < voxels.voxels.size(); ++i) {
        if (!keep_out[i]) continue;
        const SuperVoxel& v = voxels.voxels[i];
        for (int k = 0; k < v.count; ++k) {
            const int p = voxels.members[size_t(v.first + k)];
            if (shadow_range_[size_t(p)] != 0.f) continue;
            shadow_range_[size_t(p)] = scan.range_m[p];
            shadow_pixels_.push_back(p);
        }
    }
}

void AdaptiveBackground::retire_see_through(const ScanPoints& scan, const ScanGeometry& geom) {
    if (phase_ == Phase::Ready && bp_.retire_see_through)
        model_.retire_see_through(scan, geom, bp_, vp_);
}

// A surface revealed behind a start-up person that the model's neighbouring voxels already cover
// never moves, so it never joins the model, and without a surface of its own each track's ROI
// passing by hands it to segmentation as a person-sized object (issue 16, the crowd's pillar).
// Its return, seen at one range for absorb_static_scans scans outside every ROI (what passes in
// front does not count against it: the surface behind is hidden, not gone), becomes the pixel's
// surface, which the ROIs skip.
void AdaptiveBackground::fill_shadow(int p, float r, bool moving) {
    const size_t i = size_t(p);
    // Only what lies behind the kept-out object was hidden by it: at its range, or nearer, it may
    // be that person, back. Moving here: inside a ROI, a track's.
    if (moving || r <= shadow_range_[i] + vp_.radius || !model_.is_background(p, r)) return;
    // Within a voxel radius: the surface is known to that, as the model's voxels know it.
    if (std::fabs(r - shadow_seen_[i]) <= vp_.radius) {
        covered_scans_[i] = uint8_t(std::min(255, covered_scans_[i] + 1));
    } else if (r > shadow_seen_[i]) {  // farther: the earlier range was something in front
        shadow_seen_[i] = r;
        covered_scans_[i] = 1;
    }
    if (covered_scans_[i] < bp_.absorb_static_scans) return;
    model_.set_surface(p, shadow_seen_[i]);
    shadow_range_[i] = 0;
}

void AdaptiveBackground::count_static(const ScanPoints& scan, const std::vector<uint8_t>& moving) {
    const size_t n = size_t(scan.w) * scan.h;
    if (bp_.absorb_static_scans <= 0) return;
    if (prev_range_.size() != n) {
        prev_range_.assign(n, 0.f);
        static_scans_.assign(n, 0);
    }
    count_static_scans(scan.range_m.data(), moving.data(), n, bp_.absorb_tolerance,
                       prev_range_.data(), static_scans_.data());
    if (shadow_range_.size() != n) {  // another image size: no shadow
        clear_shadow();
        return;
    }
    // Only the shadow's pixels (a few thousand), not the whole image; filled ones leave the list.
    for (const int p : shadow_pixels_) fill_shadow(p, scan.range_m[size_t(p)], moving[size_t(p)]);
    shadow_pixels_.erase(std::remove_if(shadow_pixels_.begin(), shadow_pixels_.end(),
                                        [&](int p) { return shadow_range_[size_t(p)] == 0.f; }),
                         shadow_pixels_.end());
}

void AdaptiveBackground::absorb_static(const ScanPoints& scan, const ScanGeometry& geom,
                                       const VoxelSet& voxels, const std::vector<Object>& objects,
                                       const std::vector<uint32_t>& object_track,
                                       const std::vector<Track>& tracks) {
    const int need = bp_.absorb_static_scans;
    if (need <= 0 || phase_ != Phase::Ready || static_scans_.empty()) return;
    std::vector<int> blocked_objects;
    for (size_t i = 0; i < objects.size(); ++i) {
        const Object& o = objects[i];
        const bool tracked = i < object_track.size() && object_track[i] != 0;
        if (o.person || tracked || near_track(tracks, o.centroid, track_radius_m_ + 0.5f * o.width))
            blocked_objects.push_back(int(i));
    }
    std::vector<char> blocked;
    keep_out_person_columns(voxels, objects, blocked_objects, column_rho(), blocked);
    std::vector<int> which;
    for (size_t i = 0; i < voxels.voxels.size(); ++i) {
        // Within a track's ROI radius: a standing person's edges, the floor at its feet and
        // fragments outside this scan's object stay put too, yet are no background.
        if (blocked[i] || near_track(tracks, voxels.voxels[i].centre, track_radius_m_)) continue;
        const SuperVoxel& v = voxels.voxels[i];
        bool still = true;
        for (int k = 0; k < v.count && still; ++k)
            still = static_scans_[size_t(voxels.members[size_t(v.first + k)])] >= need;
        if (still) which.push_back(int(i));
    }
    if (!which.empty()) model_.add(scan, geom, voxels, which, bp_, vp_);
}

std::vector<uint32_t> AdaptiveBackground::absorb_unmoved_tracks(
    const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& voxels,
    const std::vector<Object>& objects, const std::vector<uint32_t>& object_track,
    const std::vector<Track>& tracks) {
    std::vector<uint32_t> absorbed;
    for (uint32_t id :
         unmoved_tracks(tracks, phase_ == Phase::Ready, bp_, frame_period_s_, track_origins_)) {
        std::vector<int> which;
        for (size_t i = 0; i < objects.size() && i < object_track.size(); ++i)
            if (object_track[i] == id)
                which.insert(which.end(), objects[i].voxels.begin(), objects[i].voxels.end());
        if (which.empty()) continue;  // not seen this scan: decide when it is
        model_.add(scan, geom, voxels, which, bp_, vp_);
        absorbed.push_back(id);
    }
    return absorbed;
}

void AdaptiveBackground::hold_unmoved_new_tracks(const std::vector<Track>& tracks,
                                                 std::vector<TrackOutput>& reported) const {
    if (!bp_.hold_unmoved_new_tracks) return;
    auto unmoved = [&](const TrackOutput& out_track) {
        for (const Track& t : tracks) {
            if (t.id != out_track.id) continue;
            const auto it = track_origins_.find(t.birth_id);
            return it != track_origins_.end() && it->second.born_ready &&
                   it->second.excursion <= bp_.hold_unmoved_radius;
        }
        return false;
    };
    reported.erase(std::remove_if(reported.begin(), reported.end(), unmoved), reported.end());
}

}  // namespace persontrack::perception
