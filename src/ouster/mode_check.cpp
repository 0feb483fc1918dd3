// Wrong-mode detection from what a scan holds: measurement ids past the metadata's width (the
// stream is wider) or, scan after scan, nothing in the upper half of the columns (narrower).
#include "persontrack/ouster/mode_check.h"

namespace persontrack::ouster {

namespace {

// Highest column index with data (status bit 0), -1 if none.
int last_valid_column(const LidarScan& s) {
    for (int c = s.w - 1; c >= 0; --c)
        if (static_cast<size_t>(c) < s.status.size() && (s.status[static_cast<size_t>(c)] & 1u))
            return c;
    return -1;
}

// The metadata's column_window spans every column (else a narrow scan is the window's doing).
bool full_window(const SensorInfo& info) {
    const int w = info.columns_per_frame, c0 = info.column_window[0], c1 = info.column_window[1];
    return c0 < 0 || c1 < 0 || c0 >= w || c1 >= w || (c0 == 0 && (c1 == 0 || c1 == w - 1));
}

}  // namespace

ModeVerdict check_mode(ModeCheck& st, const LidarScan& scan, const BatcherCounters& counters,
                       const SensorInfo& info) {
    ModeVerdict v;
    const uint64_t new_bad_ids = counters.bad_measurement_id - st.seen_bad_ids;
    // Both count only packets that passed packet_check.h (a wider mode's own, not junk).
    const uint64_t new_wide = counters.wide_packets - st.seen_wide;
    st.seen_bad_ids = counters.bad_measurement_id;
    st.seen_wide = counters.wide_packets;
    const int last = last_valid_column(scan);
    const bool narrow = full_window(info) && last >= 0 && 2 * (last + 1) <= scan.w;
    st.narrow_run = narrow ? st.narrow_run + 1 : 0;
    // More than a stray corrupt packet or column: the sensor's frames are wider.
    const bool wide = new_wide >= kWidePackets || new_bad_ids >= 32;
    if (!st.mismatched && (wide || st.narrow_run >= kNarrowScans)) {
        st.mismatched = true;
        const std::string meta =
            " of the metadata's " + std::to_string(scan.w) + " (metadata: " + info.lidar_mode + ")";
        const std::string then = "; scans are not processed until the stream fits the metadata";
        v.reason =
            wide ? "lidar mode mismatch: the sensor runs a wider mode: since the last scan " +
                       std::to_string(new_wide) + " packets and " + std::to_string(new_bad_ids) +
                       " columns had measurement ids past column " + std::to_string(scan.w - 1) +
                       meta
                 : "lidar mode mismatch: the sensor runs a narrower mode: " +
                       std::to_string(kNarrowScans) + " scans in a row held only columns 0.." +
                       std::to_string(last) + meta;
        v.error = v.reason + then;
    } else if (st.mismatched && !wide && !narrow && last >= 0) {
        st.mismatched = false;
        v.recovered = true;
    }
    v.drop = st.mismatched;
    if (v.drop) ++st.mismatched_scans;
    return v;
}

}  // namespace persontrack::ouster
