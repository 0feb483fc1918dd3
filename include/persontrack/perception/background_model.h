// Background model (thesis 4.2.1) with an O(1) per-point test for background subtraction (4.2.2),
// and its upkeep: creation, calibration and the adaptive additions after start-up.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "persontrack/perception/background_cover.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"
#include "persontrack/perception/tracker.h"
#include "persontrack/perception/unmoved_tracks.h"

namespace persontrack::perception {

struct BackgroundVoxel {
    Eigen::Vector3f centre{0, 0, 0};
    int pixels = 0;       // member pixels owned at creation (for see-through checks)
    bool ground = false;  // a floor voxel: on a levelled view it covers a thin slab only
    float z_reach = 0;    // m, farthest member point from the centre in height (floor voxels)
    bool retired = false;
};

class BackgroundModel {
public:
    void clear();
    bool empty() const { return live_ == 0; }
    int size() const { return live_; }
    // Adds the chosen voxels of a scan (`which` indexes set.voxels) and the intervals they cover.
    void add(const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& set,
             const std::vector<int>& which, const BackgroundParams& bp, const VoxelParams& vp);
    // Recomputes every per-pixel range interval: a pixel's ray is static where it passes within
    // radius_factor * r of a live background voxel centre.
    void rebuild(const ScanGeometry& geom, const BackgroundParams& bp, const VoxelParams& vp);
    const RangeSlot* slots() const { return slots_.data(); }  // w * h, once the model is made
    // True if a return at `range` on pixel p lies within 2r of some background voxel (Alg. 2).
    bool is_background(int p, float range) const {
        const RangeSlot& s = slots_[size_t(p)];
        return (range >= s.lo[0] && range <= s.hi[0]) || (range >= s.lo[1] && range <= s.hi[1]);
    }
    // Range of the background surface seen on pixel p at creation, 0 if none.
    float surface_range(int p) const {
        return owner_range_.empty() ? 0.f : owner_range_[size_t(p)];
    }
    // Gives pixel p, which has no surface, `range` as its surface (it joins no voxel).
    void set_surface(int p, float range) {
        if (size_t(p) < owner_range_.size() && owner_[size_t(p)] < 0)
            owner_range_[size_t(p)] = range;
    }
    // Counts pixels now seen through (longer range or no return) per voxel and retires voxels seen
    // through for bp.retire_scans scans in a row. Returns how many were retired (model rebuilt).
    int retire_see_through(const ScanPoints& scan, const ScanGeometry& geom,
                           const BackgroundParams& bp, const VoxelParams& vp);
    const std::vector<BackgroundVoxel>& voxels() const { return voxels_; }

private:
    // Adds voxel i's intervals to the pixels of its window (only to marked ones if mark given).
    void cover(const ScanGeometry& geom, size_t i, float rho, const std::vector<uint8_t>* mark);
    void count_owned();  // seen_: per voxel, the pixels it owns
    // Recomputes the pixels around the given (retired) voxels from the live voxels near them.
    void rebuild_around(const ScanGeometry& geom, const std::vector<size_t>& changed, float rho);

    std::vector<BackgroundVoxel> voxels_;
    std::vector<RangeSlot> slots_;
    std::vector<int32_t> owner_;      // per pixel: background voxel whose member it was, -1
    std::vector<float> owner_range_;  // per pixel: its range then
    std::vector<uint16_t> through_;   // per voxel: pixels seen through in the current scan
    std::vector<uint16_t> seen_;      // per voxel: pixels it owns (count_owned)
    std::vector<uint8_t> streak_;
    std::vector<int> seeds_;                    // per voxel: the centre pixel
    std::vector<float> dir_x_, dir_y_, dir_z_;  // pixel rays of the sensor
    int live_ = 0;
    int w_ = 0, h_ = 0;
    float floor_cover_ = 0;  // m, BackgroundParams::floor_cover_m
};

// The model through its life: built from the first scan (4.2.1), refined by the calibration
// scans, then kept up to date with what stays put and is no person (adaptive background).
class AdaptiveBackground {
public:
    // track_radius_m: a track's ROI radius, within which nothing joins the model.
    AdaptiveBackground(const BackgroundParams& bp, const VoxelParams& vp, float track_radius_m,
                       float frame_period_s);
    // New settings; a changed voxel radius or radius factor rebuilds the model from the next scan.
    void set_params(const BackgroundParams& bp, const VoxelParams& vp, float track_radius_m,
                    float frame_period_s);
    void forget();  // model, origins and counters (sensor restart, new lidar mode)

    bool needs_creation() const { return phase_ == Phase::Create; }
    bool ready() const { return phase_ == Phase::Ready; }
    int size() const { return model_.size(); }
    const BackgroundModel& model() const { return model_; }

    // 4.2.1: every voxel of the first scan that is no person's.
    void create(const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& voxels,
                const std::vector<Object>& objects);
    // 4.2.1 calibration (no-op once ready): what the model missed and is no person (nor near a
    // track, nor near a person seen while building) joins it.
    void calibrate(const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& voxels,
                   const std::vector<Object>& objects, const std::vector<Track>& tracks);
    // Retires voxels the sensor now sees through (when ready and enabled).
    void retire_see_through(const ScanPoints& scan, const ScanGeometry& geom);
    // Counts per pixel the scans a moving return stayed put (moving: per-pixel flags); a covered
    // return behind what a kept-out object hid at creation, seen that long outside every ROI,
    // becomes that pixel's surface (fill_shadow).
    void count_static(const ScanPoints& scan, const std::vector<uint8_t>& moving);
    // Voxels that stayed put for absorb_static_scans and belong to no person or track join the
    // model (walls revealed from a start-up shadow, moved furniture). object_track: per object,
    // the track it was assigned to or 0.
    void absorb_static(const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& voxels,
                       const std::vector<Object>& objects,
                       const std::vector<uint32_t>& object_track, const std::vector<Track>& tracks);
    // Tracks born after start-up that never moved are revealed surfaces: their objects join the
    // model. Returns the ids of those tracks, for the tracker to drop.
    std::vector<uint32_t> absorb_unmoved_tracks(const ScanPoints& scan, const ScanGeometry& geom,
                                                const VoxelSet& voxels,
                                                const std::vector<Object>& objects,
                                                const std::vector<uint32_t>& object_track,
                                                const std::vector<Track>& tracks);
    // Persons walk into view: a track born after start-up is reported once it has moved.
    void hold_unmoved_new_tracks(const std::vector<Track>& tracks,
                                 std::vector<TrackOutput>& reported) const;

private:
    enum class Phase { Create, Calibrate, Ready };
    // A background voxel makes static what lies within this of its centre (Alg. 2).
    float column_rho() const { return bp_.radius_factor * vp_.radius; }
    void add_non_person_voxels(const ScanPoints& scan, const ScanGeometry& geom,
                               const VoxelSet& voxels, const std::vector<Object>& objects,
                               const std::vector<Track>* near_tracks);
    // Pixel p of a start-up shadow returns r: once it stays, r is its surface.
    void fill_shadow(int p, float r, bool moving);
    // Remembers the ranges of the kept-out voxels' pixels: what lies behind them is unseen.
    void note_shadow(const ScanPoints& scan, const VoxelSet& voxels,
                     const std::vector<char>& keep_out);
    void clear_shadow();

    BackgroundParams bp_;
    VoxelParams vp_;
    float track_radius_m_ = 0;
    float frame_period_s_ = 0;
    BackgroundModel model_;
    Phase phase_ = Phase::Create;
    int calibration_left_ = 0;
    std::vector<Eigen::Vector3f> person_memory_;  // person centroids seen while building
    std::vector<float> prev_range_;               // last scan's ranges, for the static counters
    std::vector<uint8_t> static_scans_;   // per pixel: scans it has been moving but unchanged
    std::vector<uint8_t> covered_scans_;  // per shadow pixel: scans seen at shadow_seen_
    std::vector<float> shadow_seen_;      // per shadow pixel: the farthest covered range seen
    std::vector<float> shadow_range_;  // per pixel: range of a kept-out object on it, until filled
    std::vector<int> shadow_pixels_;   // the pixels whose shadow_range_ is set
    std::unordered_map<uint32_t, TrackOrigin> track_origins_;  // where each track appeared
};

}  // namespace persontrack::perception
