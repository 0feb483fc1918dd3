// The sensor's pose in the building ("site") frame, and tracks moved into that frame.
#pragma once

#include "persontrack/perception/frame_result.h"

namespace persontrack::zones {

// Position of the sensor's origin in the site frame (m) and its orientation: yaw about the
// site's z, then pitch about y, then roll about x (degrees): site = T + Rz Ry Rx * sensor.
struct SitePose {
    double x = 0, y = 0, z = 0;
    double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
};

struct Vec3 {
    double x = 0, y = 0, z = 0;
};

Vec3 to_site(const SitePose& pose, Vec3 sensor);    // a position
Vec3 rotate_to_site(const SitePose& pose, Vec3 v);  // a direction or velocity
Vec3 to_sensor(const SitePose& pose, Vec3 site);    // the inverse of to_site
// Every track's (and tentative track's) x, y, z and vx, vy into the site frame; the box sizes
// stay as measured.
void tracks_to_site(const SitePose& pose, perception::FrameResult& result);

}  // namespace persontrack::zones
