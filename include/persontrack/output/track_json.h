// The track stream's JSON lines (DESIGN.md "Track stream"): VERSION, TRACKS, STATUS, ERROR.
#pragma once

#include <cstdint>
#include <string>

#include "persontrack/perception/frame_result.h"

namespace persontrack::output {

constexpr int kProtoMajor = 1;
constexpr int kProtoMinor = 0;

// One TRACKS line (no trailing newline). host_time_ns is the host's wall clock in ns since epoch.
std::string tracks_line(const perception::FrameResult& result, uint64_t host_time_ns,
                        double latency_ms);
// ISO-8601 UTC with milliseconds: "2026-12-12T08:36:17.123Z".
std::string iso_time(uint64_t host_time_ns);

}  // namespace persontrack::output
