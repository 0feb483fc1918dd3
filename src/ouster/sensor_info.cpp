// Names of the enums as they appear in Ouster metadata.
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

const char* to_string(LidarProfile profile) {
    switch (profile) {
        case LidarProfile::Legacy:
            return "LEGACY";
        case LidarProfile::RNG19_RFL8_SIG16_NIR16:
            return "RNG19_RFL8_SIG16_NIR16";
        case LidarProfile::RNG15_RFL8_NIR8:
            return "RNG15_RFL8_NIR8";
        case LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL:
            return "RNG19_RFL8_SIG16_NIR16_DUAL";
    }
    return "UNKNOWN";
}

}  // namespace persontrack::ouster
