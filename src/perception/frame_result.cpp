// Names of track states as they appear in the JSON stream (part of its contract: keep them).
#include "persontrack/perception/frame_result.h"

namespace persontrack::perception {

const char* to_string(TrackState state) {
    switch (state) {
        case TrackState::Tentative:
            return "tentative";
        case TrackState::Confirmed:
            return "confirmed";
        case TrackState::Coasting:
            return "coasting";
    }
    return "unknown";
}

}  // namespace persontrack::perception
