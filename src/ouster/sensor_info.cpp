// Names of the IMU profiles as they appear in Ouster metadata (lidar profiles: packet_format.cpp).
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

const char* to_string(ImuProfile profile) {
    return profile == ImuProfile::Legacy ? "LEGACY" : "ACCEL32_GYRO32_NMEA";
}

}  // namespace persontrack::ouster
