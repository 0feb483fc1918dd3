// Scans that never reached the pipeline (packet loss, a silent sensor), from the frame ids.
#pragma once

#include <cstdint>

namespace persontrack::perception {

class FrameGap {
public:
    // Scans the sensor made between the previous frame id and this one (0 for the first scan;
    // 0 or less when the id repeats or went backwards).
    int missed_before(uint16_t frame_id) {
        const int missed = have_ ? int(uint16_t(frame_id - last_)) - 1 : 0;
        have_ = true;
        last_ = frame_id;
        return missed;
    }
    void reset() { have_ = false; }

private:
    bool have_ = false;  // last_ is the previous scan's
    uint16_t last_ = 0;
};

}  // namespace persontrack::perception
