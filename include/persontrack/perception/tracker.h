// Temporal integration (thesis 4.5): track handler with GNN update, recover by distance (Alg. 3)
// and predicted regions of interest, plus the future-work options named in TrackerParams.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

struct TrackRecord {  // one kept past state
    Eigen::Vector3f centre{0, 0, 0};
    Eigen::Vector3f dims{0, 0, 0};  // width, length, height
    Eigen::Vector2f shift{0, 0};    // m per scan
    int scan = 0;                   // tracker scan counter when recorded
};

struct Track {
    uint32_t id = 0;
    uint32_t birth_id = 0;  // the id it was created with (a revived track takes another)
    bool confirmed = false;
    bool coasting = false;            // missed, but hidden behind something closer
    int hits = 0;                     // person classifications assigned (within the confirm window)
    int scans = 0;                    // scans since creation, counting the first
    int missed = 0;                   // tracking attempts without a person match
    int coasted = 0;                  // scans not counted as missed because the track was hidden
    Eigen::Vector3f centre{0, 0, 0};  // last person-matched centroid
    Eigen::Vector2f shift{0, 0};      // last shift per scan
    Eigen::Vector3f dims{0, 0, 0};
    int points = 0;
    std::deque<TrackRecord> history;
    Eigen::Vector4f kf_x{0, 0, 0, 0};  // Kalman state x, y, vx, vy (m, m/s)
    Eigen::Matrix4f kf_p = Eigen::Matrix4f::Identity();
    Eigen::Vector3f predicted{0, 0, 0};  // where it is expected in the current scan
};

struct LostTrack {  // a confirmed track deleted for missed scans (or long hidden), to revive
    uint32_t id = 0;
    Eigen::Vector2f at{0, 0};  // ground-plane centre of its last person match
    float height = 0;          // m, mean over its kept states
    int scan = 0;              // tracker scan it was deleted in
    int seen = 0;              // tracker scan of its last person match
    bool live = false;         // not deleted: hidden for revive_stale_s, so maybe still walking on
};

// Ground-plane (bird's-eye) distance between two points.
inline float ground_distance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return (a.head<2>() - b.head<2>()).norm();
}

// Whether some track's centre lies within `radius` of c on the ground plane.
bool near_track(const std::vector<Track>& tracks, const Eigen::Vector3f& c, float radius);

struct RoiSphere {
    Eigen::Vector3f centre{0, 0, 0};
    float radius = 0;
};

class Tracker {
public:
    // `occluded(p)`: whether point p is hidden from the sensor by something closer this scan.
    using OcclusionQuery = std::function<bool(const Eigen::Vector3f&)>;

    Tracker(const TrackerParams& params, float frame_period_s);
    void set_params(const TrackerParams& params, float frame_period_s);
    void reset();            // forgets tracks; ids keep counting so none is ever reused
    void drop(uint32_t id);  // deletes one track (found to be no person)
    // n scans the sensor made that never reached the tracker (loss, silence): each is a missed
    // scan for every track, so stale tracks die on sensor time, not on the scans we received.
    void skip_scans(int n);

    // One scan: `objects` are all segmented objects (Object::person set by the classifier).
    // object_track (if given) receives, per object, the id of the track it was assigned to or 0.
    void update(const std::vector<Object>& objects, const OcclusionQuery& occluded,
                std::vector<uint32_t>* object_track = nullptr);

    // Spheres around each track's predicted centre for the next scan (4.5.3).
    std::vector<RoiSphere> predicted_rois() const;
    void outputs(std::vector<TrackOutput>& reported, std::vector<TrackOutput>* tentative) const;
    const std::vector<Track>& tracks() const { return tracks_; }
    float gate_for(const Track& t) const;  // m, this scan's update gate for the track

private:
    Eigen::Vector2f velocity_per_scan(const Track& t) const;
    int extrapolated_scans(const Track& t) const;  // scans of velocity added to the centre
    bool extrapolating(const Track& t) const;      // this scan still adds velocity (not capped)
    void predict(Track& t);
    void person_update(Track& t, const Object& o);
    void recover_update(Track& t, const Object& o);
    bool loosely_person(const Object& o) const;
    TrackOutput to_output(const Track& t) const;
    // The steps of update(), in order.
    struct ScanMatch;
    struct Costs {  // tracks x persons, row-major; gated-out pairs are infinite
        std::vector<float> cost;
        int rows = 0, cols = 0;
        float max_gate = 0;
    };
    Costs costs(const std::vector<Object>& objects, const std::vector<int>& persons) const;
    std::vector<int> assign(const Costs& c) const;  // per track: index in persons, or -1
    void update_matched(const std::vector<Object>& objects, const std::vector<int>& match,
                        ScanMatch& m);
    bool recover(Track& t, const std::vector<Object>& objects, ScanMatch& m);
    void coast_or_miss(Track& t, const OcclusionQuery& occluded) const;
    void create_tracks(const std::vector<Object>& objects, ScanMatch& m);
    void confirm_if_due(Track& t, ScanMatch& m) const;
    bool eliminated(const Track& t) const;
    void delete_eliminated();  // lost confirmed tracks are kept in lost_ to be revived
    // Tracks confirmed this scan (by id) that revive a lost track take its id.
    void revive_confirmed(const std::vector<uint32_t>& confirmed_now,
                          std::vector<uint32_t>* object_track);

    TrackerParams p_;
    float period_ = 0.1f;
    std::vector<Track> tracks_;
    std::vector<LostTrack> lost_;
    uint32_t next_id_ = 1;
    int scan_ = 0;
};

}  // namespace persontrack::perception
