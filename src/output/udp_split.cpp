// Splitting a TRACKS line to fit UDP datagrams: whole tracks per part, never a cut object.
#include <string>
#include <vector>

#include "persontrack/output/track_json.h"
#include "persontrack/output/udp_publisher.h"

namespace persontrack::output {
namespace {

// tracks_line() starts with {"class":"TRACKS", so the part fields go right after it.
std::string with_part(std::string line, size_t part, size_t parts) {
    const std::string head = "{\"class\":\"TRACKS\",";
    const std::string fields =
        "\"part\":" + std::to_string(part) + ",\"parts\":" + std::to_string(parts) + ",";
    if (line.compare(0, head.size(), head) == 0) line.insert(head.size(), fields);
    return line;
}

}  // namespace

std::vector<std::string> split_tracks_lines(const perception::FrameResult& result,
                                            uint64_t host_time_ns, double latency_ms,
                                            size_t max_bytes) {
    std::string whole = tracks_line(result, host_time_ns, latency_ms);
    if (whole.size() + 1 <= max_bytes) return {std::move(whole)};

    // Greedy packing; 32 bytes leave room for the part fields of up to 9999 parts.
    const size_t budget = max_bytes > 32 ? max_bytes - 32 : 0;
    std::vector<perception::FrameResult> parts;
    perception::FrameResult part = result;
    part.tracks.clear();
    part.tentative.clear();  // tentative tracks are debugging detail: not sent split
    for (const auto& t : result.tracks) {
        part.tracks.push_back(t);
        if (part.tracks.size() > 1 &&
            tracks_line(part, host_time_ns, latency_ms).size() + 1 > budget) {
            part.tracks.pop_back();
            parts.push_back(part);
            part.tracks.assign(1, t);
        }
    }
    parts.push_back(part);
    std::vector<std::string> lines;
    for (size_t i = 0; i < parts.size(); ++i)
        lines.push_back(
            with_part(tracks_line(parts[i], host_time_ns, latency_ms), i + 1, parts.size()));
    return lines;
}

}  // namespace persontrack::output
