// The thesis's pipeline (Figure 4.1): each stage returns a named value for the next one; the
// stages themselves live in their own files.
#include "persontrack/perception/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "persontrack/numeric.h"
#include "persontrack/perception/background_model.h"
#include "persontrack/perception/classifier.h"
#include "persontrack/perception/debug_frame.h"
#include "persontrack/perception/frame_gap.h"
#include "persontrack/perception/furniture_split.h"
#include "persontrack/perception/level_frame.h"
#include "persontrack/perception/mixed_pixels.h"
#include "persontrack/perception/movement.h"
#include "persontrack/perception/object_split.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"
#include "persontrack/perception/tracker.h"
#include "persontrack/perception/view_motion.h"

namespace persontrack::perception {

namespace {

class Stopwatch {
public:
    double lap() {  // ms since the last lap (or the start)
        const auto now = std::chrono::steady_clock::now();
        const double ms = std::chrono::duration<double, std::milli>(now - t_).count();
        t_ = now;
        return ms;
    }

private:
    std::chrono::steady_clock::time_point t_ = std::chrono::steady_clock::now();
};

// This thread's CPU time (ms): the creation's cost apart from waiting for a core.
double thread_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

bool has_image(const ScanPoints& scan) {
    const size_t n = size_t(scan.w) * scan.h;
    return n > 0 && scan.range_m.size() == n && scan.dir_x.size() == n;
}

int dense_off_ground(const VoxelSet& voxels) {
    return int(std::count_if(voxels.voxels.begin(), voxels.voxels.end(),
                             [](const SuperVoxel& v) { return !v.sparse && !v.ground; }));
}

int persons_in(const std::vector<Object>& objects) {
    return int(
        std::count_if(objects.begin(), objects.end(), [](const Object& o) { return o.person; }));
}

}  // namespace

// What the scan's detection hands to tracking and to the background upkeep.
struct Detection {
    MovingPoints moving;  // none on the creation scan: the whole scan was voxelized
    const VoxelSet& voxels;
    std::vector<Object> objects;  // segmented and classified
};

// The geometry of the sensor's image, its tilt and the floor, all read at the creation scan.
struct Scene {
    ScanGeometry geom;
    float floor_z = 0;
    Tilt tilt;
    Eigen::Matrix3f to_level = Eigen::Matrix3f::Identity();  // sensor -> perception frame
    std::vector<float> lowest_elevation_by_az;  // level frame, when tilted (GroundContext)
    std::vector<float> highest_elevation_by_az;
};

// Bins of the lowest-beam table of a tilted sensor (5 degrees each).
constexpr int kElevationBins = 72;

struct Pipeline::Impl {
    PipelineParams params;
    AdaptiveBackground background;
    Tracker tracker;
    FrameGap frames;
    Scene scene;
    std::vector<RoiSphere> rois;  // predicted by the last scan's tracking for this one (4.5.3)
    VoxelScratch scratch;         // buffers kept between scans: voxelization allocates nothing
    VoxelSet voxels;
    ViewMotion view_motion;      // the sensor bumped or moving (issue 20)
    GravityEstimator gravity;    // the IMU's still accelerometer readings (issue 14)
    ScanPoints levelled;         // the scan in the level frame, when the sensor is tilted
    ScanPoints unmixed;          // the scan without its mixed pixels
    bool raw_voxelized = false;  // `voxels` holds the creation scan's, as it came (floor tilt)

    explicit Impl(const PipelineParams& p)
        : params(p),
          background(p.background, p.voxel, p.tracker.roi_radius_m, p.frame_period_s),
          tracker(p.tracker, p.frame_period_s),
          view_motion(p.view_motion) {}

    FrameResult process(const ScanPoints& raw) {
        Stopwatch total;
        FrameResult out;
        out.frame_id = raw.frame_id;
        out.sensor_time_ns = raw.sensor_time_ns;
        if (!has_image(raw)) return out;
        if (scene.geom.valid() && (scene.geom.w != raw.w || scene.geom.h != raw.h))
            forget();  // another lidar mode
        const bool moving = view_moves(raw, out);
        out.timings.view_motion = total.lap();
        if (moving) return out;  // no tracks until the view is still again
        const ScanPoints& scan_in = without_mixed_pixels(raw);
        const bool create = background.needs_creation();
        if (create) choose_frame(scan_in);
        const ScanPoints& scan = perception_view(scan_in);

        const Detection found =
            create ? detect_whole_scan(scan, out) : detect_moving_objects(scan, out);
        tracker.skip_scans(frames.missed_before(scan.frame_id));  // lost scans are missed ones
        const std::vector<uint32_t> object_track = track(scan, found.objects, out);
        keep_background(scan, found, object_track, out);
        Stopwatch upkeep;
        keep_unmoved_tracks(scan, found, object_track, out);
        report_in_frame(out);
        out.timings.upkeep = upkeep.lap();

        out.background_ready = background.ready();
        out.background_voxels = background.size();
        if (params.debug)
            fill_debug(scan, found.moving.flags, found.voxels, found.objects, object_track,
                       out.debug);
        out.timings.total = out.timings.view_motion + total.lap();
        return out;
    }

    // 4.2.1: the first scan is voxelized, segmented and classified in full; persons stay out of
    // the background model built from it.
    Detection detect_whole_scan(const ScanPoints& scan, FrameResult& out) {
        Stopwatch all, stage;
        const double cpu0 = thread_cpu_ms();
        if (!raw_voxelized || scene.tilt.applied)
            voxelize(scan, scene.geom, params.voxel, nullptr, scratch, voxels);
        raw_voxelized = false;
        if (scene.tilt.applied) {
            scene.lowest_elevation_by_az = beam_elevations(scan, /*highest=*/false);
            scene.highest_elevation_by_az = beam_elevations(scan, /*highest=*/true);
        }
        scene.floor_z = estimate_floor_z(voxels, params.voxel);
        mark_ground(voxels, scene.floor_z, params.voxel);
        out.timings.voxelize = stage.lap();
        // Heads of static things are none: no person splits.
        std::vector<Object> objects = segment_objects(scan, voxels, /*split_persons=*/false);
        out.timings.segmentation = stage.lap();
        classify(objects, voxels, params.classifier, /*occluders_must_be_persons=*/true, ground());
        out.timings.classification = stage.lap();
        background.create(scan, scene.geom, voxels, objects);
        out.timings.background_build = all.lap();
        out.timings.background_build_cpu = thread_cpu_ms() - cpu0;
        out.objects = int(objects.size());
        out.persons = persons_in(objects);
        return {MovingPoints{}, voxels, std::move(objects)};
    }

    // 4.2.2 movement detection with the predicted ROIs (4.5.3), 4.1 voxelization of those
    // points, 4.3 segmentation, 4.4 classification; calibration scans refine the model.
    Detection detect_moving_objects(const ScanPoints& scan, FrameResult& out) {
        Stopwatch stage;
        background.retire_see_through(scan, scene.geom);
        MovingPoints moving = detect_moving(scan, scene.geom, background.model(), rois, params);
        background.count_static(scan, moving.flags);
        out.timings.background = stage.lap();
        const VoxelSet& moving_voxels = voxelize_moving(scan, moving.pixels);
        out.timings.voxelize = stage.lap();
        std::vector<Object> objects = segment_objects(scan, moving_voxels, /*split_persons=*/true);
        out.timings.segmentation = stage.lap();
        classify(objects, moving_voxels, params.classifier, /*occluders_must_be_persons=*/false,
                 ground());
        out.timings.classification = stage.lap();
        if (!background.ready()) {
            background.calibrate(scan, scene.geom, moving_voxels, objects, tracker.tracks());
            out.timings.background_build = stage.lap();
        }
        out.moving_points = int(moving.pixels.size());
        out.moving_voxels = dense_off_ground(moving_voxels);
        out.objects = int(objects.size());
        out.persons = persons_in(objects);
        return {std::move(moving), moving_voxels, std::move(objects)};
    }

    // Voxels under the minimum density are set aside (Alg. 2 l. 7-9).
    const VoxelSet& voxelize_moving(const ScanPoints& scan, const std::vector<int>& pixels) {
        voxelize(scan, scene.geom, params.voxel, &pixels, scratch, voxels);
        mark_ground(voxels, scene.floor_z, params.voxel);
        for (auto& v : voxels.voxels) v.sparse = v.count < min_points_at(v.range);
        return voxels;
    }

    // Issue 14: a far person's voxels hold as many points as the beams put in 2r x 2r there.
    int min_points_at(float range) const {
        const VoxelParams& vp = params.voxel;
        const auto& alt = scene.geom.altitude;
        if (vp.min_points_pixel_share <= 0 || alt.size() < 2 || range <= 0) return vp.min_points;
        const float row_step = (*std::max_element(alt.begin(), alt.end()) -
                                *std::min_element(alt.begin(), alt.end())) /
                               float(alt.size() - 1);
        const float side = 2 * vp.radius / range;  // rad
        const float pixels = side * side / (std::max(row_step, 1e-4f) * scene.geom.col_step);
        return std::clamp(int(vp.min_points_pixel_share * pixels), 1, vp.min_points);
    }

    // 4.3, then the splits: persons side by side or crossing, a person against furniture.
    std::vector<Object> segment_objects(const ScanPoints& scan, const VoxelSet& set,
                                        bool split_persons) const {
        SegmentationParams seg = params.segmentation;
        seg.split_persons = seg.split_persons && split_persons;
        std::vector<Object> objects;
        make_objects(scan, set, scene.geom, seg, objects);
        if (seg.split_persons) {  // two tracks predicted inside one object: persons crossing
            std::vector<Eigen::Vector3f> predicted;
            for (const RoiSphere& r : rois) predicted.push_back(r.centre);
            split_by_tracks(scan, set, seg, predicted, objects);
        }
        split_furniture(scan, set, params.segmentation, params.classifier, ground(), objects);
        return objects;
    }

    GroundContext ground() const {
        GroundContext g;
        g.floor_z = scene.floor_z;
        g.rows = scene.geom.h;
        const auto& alt = scene.geom.altitude;
        if (alt.size() >= 2) {
            g.lowest_elevation = *std::min_element(alt.begin(), alt.end());
            g.highest_elevation = *std::max_element(alt.begin(), alt.end());
            g.beam_step = (g.highest_elevation - g.lowest_elevation) / float(alt.size() - 1);
        }
        g.lowest_elevation_by_az = scene.lowest_elevation_by_az;
        g.highest_elevation_by_az = scene.highest_elevation_by_az;
        return g;
    }

    // Issue 14: the sensor's tilt, from the IMU when its packets came, else from the floor of
    // this (creation) scan; the background and everything after live in its level frame.
    void choose_frame(const ScanPoints& scan) {
        scene.geom = make_scan_geometry(scan);
        scene.tilt = estimate_tilt(scan);
        const LevelParams& lp = params.level;
        scene.tilt.applied = lp.enabled && scene.tilt.source != TiltSource::None &&
                             std::max(std::fabs(scene.tilt.pitch_deg),
                                      std::fabs(scene.tilt.roll_deg)) >= lp.min_tilt_deg;
        scene.to_level =
            scene.tilt.applied ? level_rotation(scene.tilt) : Eigen::Matrix3f::Identity();
        scene.geom.levelled = scene.tilt.applied;
        scene.geom.to_sensor = scene.to_level.transpose();
    }

    Tilt estimate_tilt(const ScanPoints& scan) {
        const LevelParams& lp = params.level;
        Eigen::Vector3f up;
        if (!lp.enabled) return Tilt{};
        if (lp.use_imu && gravity.up(lp, up)) return tilt_of(up, TiltSource::Imu);
        if (!lp.use_floor) return Tilt{};
        voxelize(scan, scene.geom, params.voxel, nullptr, scratch, voxels);
        raw_voxelized = true;  // the creation scan reuses these when the view stays as it is
        return floor_up(voxels, up) ? tilt_of(up, TiltSource::Floor) : Tilt{};
    }

    const ScanPoints& without_mixed_pixels(const ScanPoints& scan) {
        if (!params.mixed_pixels.enabled) return scan;
        // Once the model is built, a one-column sliver of a partly hidden person looks alike.
        if (background.ready() && !params.mixed_pixels.while_tracking) return scan;
        drop_mixed_pixels(scan, params.mixed_pixels, unmixed);
        return unmixed;
    }

    const ScanPoints& perception_view(const ScanPoints& scan) {
        if (!scene.tilt.applied) return scan;
        level_scan(scan, scene.to_level, levelled);
        return levelled;
    }

    // Per azimuth bin the lowest (or highest) elevation a beam reaches in the level frame.
    static std::vector<float> beam_elevations(const ScanPoints& scan, bool highest) {
        const float sign = highest ? -1.f : 1.f;      // the highest is the lowest of -dir_z
        std::vector<float> low(kElevationBins, 1.f);  // sin(elevation), then the angle
        for (size_t i = 0; i < scan.dir_z.size(); ++i) {
            const float az = std::atan2(scan.dir_y[i], scan.dir_x[i]);
            const int b =
                std::clamp(int(std::floor((az + kPi<float>) / (2 * kPi<float>)*kElevationBins)), 0,
                           kElevationBins - 1);
            low[size_t(b)] = std::min(low[size_t(b)], sign * scan.dir_z[i]);
        }
        for (float& v : low) v = sign * std::asin(std::clamp(v, -1.f, 1.f));
        return low;
    }

    // Tracks leave in the sensor frame unless the level frame is asked for.
    void report_in_frame(FrameResult& out) const {
        out.tilt = scene.tilt;
        if (!scene.tilt.applied || params.level.level_frame_tracks) return;
        tracks_to_sensor(scene.to_level, out.tracks);
        tracks_to_sensor(scene.to_level, out.tentative);
    }

    // 4.5: track update, recovery, elimination, then the ROIs predicted for the next scan.
    // Returns per object the id of the track it was assigned to, or 0.
    std::vector<uint32_t> track(const ScanPoints& scan, const std::vector<Object>& objects,
                                FrameResult& out) {
        Stopwatch stage;
        auto occluded = [&](const Eigen::Vector3f& c) {
            return hidden_behind_closer(scan, scene.geom, c, params.voxel.min_range);
        };
        std::vector<uint32_t> object_track;
        tracker.update(objects, occluded, &object_track);
        tracker.outputs(out.tracks, params.report_tentative ? &out.tentative : nullptr);
        rois = tracker.predicted_rois();
        out.timings.tracking = stage.lap();
        return object_track;
    }

    // Adaptive background: what stays put and is no person joins the model.
    void keep_background(const ScanPoints& scan, const Detection& found,
                         const std::vector<uint32_t>& object_track, FrameResult& out) {
        Stopwatch stage;
        background.absorb_static(scan, scene.geom, found.voxels, found.objects, object_track,
                                 tracker.tracks());
        out.timings.background += stage.lap();
    }

    // The "persons" that appeared where they stand join the model too; new tracks are reported
    // once they moved.
    void keep_unmoved_tracks(const ScanPoints& scan, const Detection& found,
                             const std::vector<uint32_t>& object_track, FrameResult& out) {
        for (uint32_t id : background.absorb_unmoved_tracks(
                 scan, scene.geom, found.voxels, found.objects, object_track, tracker.tracks()))
            tracker.drop(id);
        background.hold_unmoved_new_tracks(tracker.tracks(), out.tracks);
    }

    // While the view moves nothing is tracked; once it is still, a background of the new view.
    bool view_moves(const ScanPoints& scan, FrameResult& out) {
        const ViewMotionResult v = view_motion.update(scan.range_m);
        out.view_moving = v.moving;
        out.view_moves = v.moves;
        if (v.started || v.settled) forget();
        return v.moving;
    }

    void set_params(const PipelineParams& p) {
        params = p;
        view_motion.set_params(p.view_motion);
        tracker.set_params(p.tracker, p.frame_period_s);
        background.set_params(p.background, p.voxel, p.tracker.roi_radius_m, p.frame_period_s);
    }

    void forget() {
        background.forget();
        tracker.reset();
        frames.reset();
        rois.clear();
        scene = Scene{};
    }
};

Pipeline::Pipeline(const PipelineParams& params) : impl_(std::make_unique<Impl>(params)) {}
Pipeline::~Pipeline() = default;
Pipeline::Pipeline(Pipeline&&) noexcept = default;
Pipeline& Pipeline::operator=(Pipeline&&) noexcept = default;

FrameResult Pipeline::process(const ScanPoints& scan) { return impl_->process(scan); }
void Pipeline::set_params(const PipelineParams& params) { impl_->set_params(params); }
void Pipeline::add_imu(const ImuReading& reading) {
    impl_->view_motion.add_imu(reading);
    impl_->gravity.add(reading, impl_->params.level);
}
void Pipeline::reset() {
    impl_->forget();
    impl_->view_motion.reset();
    impl_->gravity.reset();
}
float Pipeline::floor_z() const { return impl_->scene.floor_z; }

}  // namespace persontrack::perception
