// The thesis's pipeline (Figure 4.1), one call per stage; the stages live in their own files.
#include "persontrack/perception/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "persontrack/perception/background_model.h"
#include "persontrack/perception/classifier.h"
#include "persontrack/perception/furniture_split.h"
#include "persontrack/perception/object_split.h"
#include "persontrack/perception/person_column.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"
#include "persontrack/perception/tracker.h"
#include "persontrack/perception/unmoved_tracks.h"

namespace persontrack::perception {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

enum class Phase { Create, Calibrate, Ready };

}  // namespace

struct Pipeline::State {
    PipelineParams params;
    Phase phase = Phase::Create;
    int calibration_left = 0;
    ScanGeometry geom;
    float floor_z = 0;
    BackgroundModel background;
    Tracker tracker;
    VoxelScratch scratch;
    VoxelSet voxels;
    std::vector<Object> objects;
    std::vector<uint32_t> object_track;
    std::vector<int> candidates;                 // pixels handed to voxelization
    std::vector<uint8_t> candidate;              // per pixel flag for the ROI merge
    std::vector<RoiSphere> rois;                 // predicted for the current scan
    std::vector<Eigen::Vector3f> person_memory;  // person centroids seen while building the model
    std::vector<float> prev_range;      // last scan's ranges, for the static-point counters
    std::vector<uint8_t> static_scans;  // per pixel: scans it has been moving but unchanged
    std::unordered_map<uint32_t, TrackOrigin> track_origins;  // where each track appeared

    bool have_frame_id = false;  // last_frame_id is the previous scan's
    uint16_t last_frame_id = 0;

    explicit State(const PipelineParams& p) : params(p), tracker(p.tracker, p.frame_period_s) {}

    void forget() {
        phase = Phase::Create;
        background.clear();
        tracker.reset();
        track_origins.clear();
        rois.clear();
        prev_range.clear();
        static_scans.clear();
        geom = ScanGeometry{};
        have_frame_id = false;
    }

    // 4.2.1: the first scan is voxelized, segmented and classified in full; persons stay out.
    void create_background(const ScanPoints& scan, FrameResult& out) {
        const auto t0 = Clock::now();
        geom = make_scan_geometry(scan);
        voxelize(scan, geom, params.voxel, nullptr, scratch, voxels);
        floor_z = estimate_floor_z(voxels, params.voxel);
        mark_ground(voxels, floor_z, params.voxel);
        out.timings.voxelize = ms_since(t0);
        segment_objects(scan, out, /*split_persons=*/false);  // heads of static things are none
        classify_objects(scan, out, /*full_scan=*/true);
        background.clear();
        person_memory.clear();
        add_non_person_voxels(scan, /*keep_near_tracks=*/false);
        out.timings.background_build = ms_since(t0);
        calibration_left = params.background.calibration_scans;
        phase = calibration_left > 0 ? Phase::Calibrate : Phase::Ready;
    }

    // 4.2.1 calibration: what the model missed and is not a person (or a track) joins it.
    void calibrate_background(const ScanPoints& scan, FrameResult& out) {
        const auto t0 = Clock::now();
        add_non_person_voxels(scan, /*keep_near_tracks=*/true);
        if (--calibration_left <= 0) phase = Phase::Ready;
        out.timings.background_build += ms_since(t0);
    }

    // A background voxel makes static what lies within this of its centre (Alg. 2).
    float column_rho() const { return params.background.radius_factor * params.voxel.radius; }

    void add_non_person_voxels(const ScanPoints& scan, bool keep_near_tracks) {
        std::vector<int> out_objects;
        for (size_t i = 0; i < objects.size(); ++i) {
            const Object& o = objects[i];
            bool out_of_model = o.person;
            const float near = params.tracker.roi_radius_m;
            if (keep_near_tracks && !out_of_model) {
                for (const auto& t : tracker.tracks())
                    if ((t.centre.head<2>() - o.centroid.head<2>()).norm() <= near)
                        out_of_model = true;
                // A person misclassified in one calibration scan is still a person.
                for (const auto& c : person_memory)
                    if ((c.head<2>() - o.centroid.head<2>()).norm() <= near) out_of_model = true;
            }
            if (out_of_model) out_objects.push_back(int(i));
        }
        std::vector<char> keep_out;
        keep_out_person_columns(voxels, objects, out_objects, column_rho(), keep_out);
        for (const auto& o : objects)
            if (o.person) person_memory.push_back(o.centroid);
        std::vector<int> which;
        for (size_t i = 0; i < voxels.voxels.size(); ++i)
            if (!keep_out[i]) which.push_back(int(i));
        background.add(scan, geom, voxels, which, params.background, params.voxel);
    }

    // 4.2.2 (Alg. 2) with the O(1) per-pixel test, plus the predicted ROIs of 4.5.3.
    void detect_movement(const ScanPoints& scan, FrameResult& out) {
        const auto t0 = Clock::now();
        if (phase == Phase::Ready && params.background.retire_see_through)
            background.retire_see_through(scan, geom, params.background, params.voxel);
        const size_t n = size_t(scan.w) * scan.h;
        candidates.clear();
        candidate.assign(n, 0);
        const float min_range = params.voxel.min_range;
        for (size_t p = 0; p < n; ++p) {
            const float r = scan.range_m[p];
            if (r < min_range || background.is_background(int(p), r)) continue;
            candidates.push_back(int(p));
            candidate[p] = 1;
        }
        for (const auto& roi : rois) add_roi(scan, roi);
        count_static(scan);
        out.moving_points = int(candidates.size());
        out.timings.background = ms_since(t0);
    }

    // Moving points that do not move: counted so they can join the model (absorb_static).
    void count_static(const ScanPoints& scan) {
        const size_t n = size_t(scan.w) * scan.h;
        if (params.background.absorb_static_scans <= 0) return;
        if (prev_range.size() != n) {
            prev_range.assign(n, 0.f);
            static_scans.assign(n, 0);
        }
        const float tol = params.background.absorb_tolerance;
        for (size_t p = 0; p < n; ++p) {
            const float r = scan.range_m[p];
            if (candidate[p] && std::fabs(r - prev_range[p]) <= tol)
                static_scans[p] = uint8_t(std::min(255, static_scans[p] + 1));
            else
                static_scans[p] = 0;
            prev_range[p] = r;
        }
    }

    // Voxels that stayed put for absorb_static_scans and belong to no person or track join
    // the model (adaptive background: walls revealed from a start-up shadow, moved furniture).
    void absorb_static(const ScanPoints& scan, FrameResult& out) {
        const int need = params.background.absorb_static_scans;
        if (need <= 0 || phase != Phase::Ready || static_scans.empty()) return;
        const auto t0 = Clock::now();
        std::vector<int> blocked_objects;
        for (size_t i = 0; i < objects.size(); ++i) {
            bool block = objects[i].person || (i < object_track.size() && object_track[i] != 0);
            for (const auto& t : tracker.tracks())
                if ((t.centre.head<2>() - objects[i].centroid.head<2>()).norm() <=
                    params.tracker.roi_radius_m + 0.5f * objects[i].width)
                    block = true;
            if (block) blocked_objects.push_back(int(i));
        }
        std::vector<char> blocked;
        keep_out_person_columns(voxels, objects, blocked_objects, column_rho(), blocked);
        std::vector<int> which;
        for (size_t i = 0; i < voxels.voxels.size(); ++i) {
            if (blocked[i] || near_track(voxels.voxels[i].centre)) continue;
            const SuperVoxel& v = voxels.voxels[i];
            bool still = true;
            for (int k = 0; k < v.count && still; ++k)
                still = static_scans[size_t(voxels.members[size_t(v.first + k)])] >= need;
            if (still) which.push_back(int(i));
        }
        if (!which.empty())
            background.add(scan, geom, voxels, which, params.background, params.voxel);
        out.timings.background += ms_since(t0);
    }

    // A track that appeared after start-up and never moved is a revealed surface: its object
    // joins the model and the track goes.
    void absorb_unmoved_tracks(const ScanPoints& scan) {
        const auto ids = unmoved_tracks(tracker.tracks(), phase == Phase::Ready, params.background,
                                        params.frame_period_s, track_origins);
        for (uint32_t id : ids) {
            std::vector<int> which;
            for (size_t i = 0; i < objects.size() && i < object_track.size(); ++i)
                if (object_track[i] == id)
                    which.insert(which.end(), objects[i].voxels.begin(), objects[i].voxels.end());
            if (which.empty()) continue;  // not seen this scan: decide when it is
            background.add(scan, geom, voxels, which, params.background, params.voxel);
            tracker.drop(id);
        }
    }

    // Persons walk into view: a track born after start-up is reported once it has moved.
    void hold_unmoved_new_tracks(FrameResult& out) const {
        if (!params.background.hold_unmoved_new_tracks) return;
        auto unmoved = [&](const TrackOutput& out_track) {
            for (const Track& t : tracker.tracks()) {
                if (t.id != out_track.id) continue;
                const auto it = track_origins.find(t.birth_id);
                return it != track_origins.end() && it->second.born_ready &&
                       it->second.excursion <= params.background.hold_unmoved_radius;
            }
            return false;
        };
        out.tracks.erase(std::remove_if(out.tracks.begin(), out.tracks.end(), unmoved),
                         out.tracks.end());
    }

    // Within a track's ROI radius on the ground plane: a standing person's edges, the floor at
    // its feet and fragments outside this scan's object stay put too, yet are no background.
    bool near_track(const Eigen::Vector3f& c) const {
        for (const auto& t : tracker.tracks())
            if ((t.centre.head<2>() - c.head<2>()).norm() <= params.tracker.roi_radius_m)
                return true;
        return false;
    }

    void add_roi(const ScanPoints& scan, const RoiSphere& roi) {
        const float dist = roi.centre.norm();
        if (dist <= 0) return;
        const float half = cone_half_angle(roi.radius, dist);
        const float el = std::asin(std::clamp(roi.centre.z() / dist, -1.f, 1.f));
        const int col = geom.col_of(std::atan2(roi.centre.y(), roi.centre.x()));
        int r0, r1;
        geom.rows_within(el, half, r0, r1);
        const int hc = geom.col_half_window(half, el);
        const float rad2 = roi.radius * roi.radius;
        for (int r = r0; r <= r1; ++r)
            for (int dc = -hc; dc <= hc; ++dc) {
                int c = (col + dc) % scan.w;
                c += c < 0 ? scan.w : 0;
                const size_t p = size_t(r) * scan.w + c;
                const float range = scan.range_m[p];
                if (candidate[p] || range < params.voxel.min_range) continue;
                const Eigen::Vector3f q(scan.x[p], scan.y[p], scan.z[p]);
                if ((q - roi.centre).squaredNorm() > rad2) continue;
                if (params.roi_skip_background_surface) {
                    const float surface = background.surface_range(int(p));
                    if (surface > 0 && range > surface - params.roi_surface_margin) continue;
                }
                candidate[p] = 1;
                candidates.push_back(int(p));
            }
    }

    // 4.1 on the moving points; voxels under the minimum density are set aside (Alg. 2 l. 7-9).
    void voxelize_moving(const ScanPoints& scan, FrameResult& out) {
        const auto t0 = Clock::now();
        voxelize(scan, geom, params.voxel, &candidates, scratch, voxels);
        mark_ground(voxels, floor_z, params.voxel);
        int moving = 0;
        for (auto& v : voxels.voxels) {
            v.sparse = v.count < params.voxel.min_points;
            moving += !v.sparse && !v.ground;
        }
        out.moving_voxels = moving;
        out.timings.voxelize = ms_since(t0);
    }

    void segment_objects(const ScanPoints& scan, FrameResult& out, bool split_persons) {
        const auto t0 = Clock::now();
        SegmentationParams seg = params.segmentation;
        seg.split_persons = seg.split_persons && split_persons;
        make_objects(scan, voxels, geom, seg, objects);
        if (seg.split_persons) {  // two tracks predicted inside one object: persons crossing
            std::vector<Eigen::Vector3f> predicted;
            for (const RoiSphere& r : rois) predicted.push_back(r.centre);
            split_by_tracks(scan, voxels, seg, predicted, objects);
        }
        out.objects = int(objects.size());
        out.timings.segmentation = ms_since(t0);
    }

    void classify_objects(const ScanPoints& scan, FrameResult& out, bool full_scan) {
        const auto t0 = Clock::now();
        GroundContext ground;
        ground.floor_z = floor_z;
        ground.rows = geom.h;
        if (!geom.altitude.empty())
            ground.lowest_elevation = *std::min_element(geom.altitude.begin(), geom.altitude.end());
        classify(objects, voxels, params.classifier, full_scan, ground);
        if (split_furniture(scan, ground))
            classify(objects, voxels, params.classifier, full_scan, ground);
        out.persons = int(std::count_if(objects.begin(), objects.end(),
                                        [](const Object& o) { return o.person; }));
        out.timings.classification = ms_since(t0);
    }

    // An object too long for a person whose top is a person's column: a person against a desk.
    bool split_furniture(const ScanPoints& scan, const GroundContext& ground) {
        if (!params.segmentation.split_furniture) return false;
        bool split = false;
        const size_t n = objects.size();
        for (size_t i = 0; i < n; ++i) {
            if (objects[i].person || objects[i].votes.shape > 0) continue;
            Object column, rest;
            if (!split_rising_column(scan, voxels, objects[i], params.segmentation, column, rest))
                continue;
            if (shape_vote(column, params.classifier, ground) < 0) continue;
            objects[i] = std::move(column);
            objects.push_back(std::move(rest));
            split = true;
        }
        return split;
    }

    // 4.5: track update, recovery, elimination, then the ROIs predicted for the next scan.
    void track(const ScanPoints& scan, FrameResult& out) {
        const auto t0 = Clock::now();
        auto occluded = [&](const Eigen::Vector3f& c) { return hidden(scan, c); };
        tracker.update(objects, occluded, &object_track);
        tracker.outputs(out.tracks, params.report_tentative ? &out.tentative : nullptr);
        rois = tracker.predicted_rois();
        out.timings.tracking = ms_since(t0);
    }

    // Something closer than c covers most of the pixels around c's direction this scan.
    bool hidden(const ScanPoints& scan, const Eigen::Vector3f& c) const {
        const float dist = c.norm();
        if (dist <= 0 || !geom.valid()) return false;
        const float el = std::asin(std::clamp(c.z() / dist, -1.f, 1.f));
        const int col = geom.col_of(std::atan2(c.y(), c.x()));
        int r0, r1;
        geom.rows_within(el, geom.max_row_step, r0, r1);
        int closer = 0, total = 0;
        for (int r = r0; r <= r1; ++r)
            for (int dc = -2; dc <= 2; ++dc) {
                const int cc = ((col + dc) % scan.w + scan.w) % scan.w;
                const float range = scan.range_m[size_t(r) * scan.w + cc];
                ++total;
                closer += range > params.voxel.min_range && range < dist - 0.4f;
            }
        return total > 0 && 2 * closer >= total;
    }

    void fill_debug(const ScanPoints& scan, FrameResult& out) const {
        DebugFrame& d = out.debug;
        d.w = scan.w;
        d.h = scan.h;
        const size_t n = size_t(scan.w) * scan.h;
        d.point_labels.assign(n, PointLabel::None);
        const bool full = candidate.size() != n;  // creation scan: every point was voxelized
        for (size_t p = 0; p < n; ++p)
            if (scan.range_m[p] > 0)
                d.point_labels[p] =
                    (!full && candidate[p]) ? PointLabel::Moving : PointLabel::Background;
        d.voxels.clear();
        d.objects.clear();
        std::vector<int> voxel_object(voxels.voxels.size(), -1);
        for (size_t i = 0; i < objects.size(); ++i)
            for (int v : objects[i].voxels) voxel_object[size_t(v)] = int(i);
        for (size_t i = 0; i < voxels.voxels.size(); ++i) {
            const SuperVoxel& v = voxels.voxels[i];
            if (v.ground)
                for (int k = 0; k < v.count; ++k)
                    d.point_labels[size_t(voxels.members[size_t(v.first + k)])] =
                        PointLabel::Ground;
            if (voxel_object[i] < 0) continue;
            DebugVoxel dv;
            dv.x = v.centre.x();
            dv.y = v.centre.y();
            dv.z = v.centre.z();
            const Eigen::Vector3f s = v.dims();
            dv.sx = s.x();
            dv.sy = s.y();
            dv.sz = s.z();
            dv.nx = v.normal.x();
            dv.ny = v.normal.y();
            dv.nz = v.normal.z();
            dv.points = v.count;
            dv.object = voxel_object[i];
            d.voxels.push_back(dv);
        }
        int next_voxel = 0;
        for (size_t i = 0; i < objects.size(); ++i) {
            const Object& o = objects[i];
            DebugObject dob;
            dob.x = o.centroid.x();
            dob.y = o.centroid.y();
            dob.z = o.centroid.z();
            dob.width = o.width;
            dob.length = o.length;
            dob.height = o.height;
            dob.min_x = o.min.x();
            dob.min_y = o.min.y();
            dob.min_z = o.min.z();
            dob.max_x = o.max.x();
            dob.max_y = o.max.y();
            dob.max_z = o.max.z();
            dob.points = o.points;
            dob.votes = o.votes;
            dob.person = o.person;
            dob.track_id = i < object_track.size() ? int(object_track[i]) : 0;
            d.objects.push_back(dob);
            if (!o.person) continue;
            for (int v : o.voxels) {
                const SuperVoxel& sv = voxels.voxels[size_t(v)];
                for (int k = 0; k < sv.count; ++k)
                    d.point_labels[size_t(voxels.members[size_t(sv.first + k)])] =
                        PointLabel::Person;
            }
        }
        // Debug voxels were appended in voxel order; list each object's own.
        for (size_t i = 0; i < d.voxels.size(); ++i)
            d.objects[size_t(d.voxels[i].object)].voxels.push_back(next_voxel++);
    }
};

Pipeline::Pipeline(const PipelineParams& params) : state_(std::make_unique<State>(params)) {}
Pipeline::~Pipeline() = default;
Pipeline::Pipeline(Pipeline&&) noexcept = default;
Pipeline& Pipeline::operator=(Pipeline&&) noexcept = default;

FrameResult Pipeline::process(const ScanPoints& scan) {
    const auto t0 = Clock::now();
    State& s = *state_;
    FrameResult out;
    out.frame_id = scan.frame_id;
    out.sensor_time_ns = scan.sensor_time_ns;
    const size_t n = size_t(scan.w) * scan.h;
    if (n == 0 || scan.range_m.size() != n || scan.dir_x.size() != n) return out;  // no image
    if (s.geom.valid() && (s.geom.w != scan.w || s.geom.h != scan.h)) s.forget();  // new mode

    if (s.phase == Phase::Create) {
        s.create_background(scan, out);  // 4.2.1: full scan voxelized, segmented, classified
    } else {
        s.detect_movement(scan, out);          // 4.2.2 + predicted ROIs (4.5.3)
        s.voxelize_moving(scan, out);          // 4.1 on the regions of interest
        s.segment_objects(scan, out, true);    // 4.3
        s.classify_objects(scan, out, false);  // 4.4
        if (s.phase == Phase::Calibrate) s.calibrate_background(scan, out);
    }
    // Scans that never reached us (packet loss, a silent sensor) are missed scans for tracking.
    if (s.have_frame_id) s.tracker.skip_scans(int(uint16_t(scan.frame_id - s.last_frame_id)) - 1);
    s.have_frame_id = true;
    s.last_frame_id = scan.frame_id;
    s.track(scan, out);             // 4.5, predicting the ROIs of the next scan
    s.absorb_static(scan, out);     // adaptive background: what stays put and is no person joins
    s.absorb_unmoved_tracks(scan);  // ... and "persons" that appeared where they stand
    s.hold_unmoved_new_tracks(out);

    out.background_ready = s.phase == Phase::Ready;
    out.background_voxels = s.background.size();
    if (s.params.debug) s.fill_debug(scan, out);
    out.timings.total = ms_since(t0);
    return out;
}

void Pipeline::set_params(const PipelineParams& params) {
    State& s = *state_;
    const bool rebuild = params.background.radius_factor != s.params.background.radius_factor ||
                         params.voxel.radius != s.params.voxel.radius;
    s.params = params;
    s.tracker.set_params(params.tracker, params.frame_period_s);
    if (rebuild && s.phase != Phase::Create) {  // the model's voxels no longer fit the method
        s.phase = Phase::Create;
        s.background.clear();
    }
}

void Pipeline::reset() { state_->forget(); }

}  // namespace persontrack::perception
