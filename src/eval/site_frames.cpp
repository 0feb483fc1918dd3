// Fused TRACKS lines -> the site truth frames they show (site_frames.h).
#include "persontrack/eval/site_frames.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace persontrack::eval {
namespace {

using nlohmann::json;

constexpr uint32_t kNoFrame = 0xffffffffu;

bool sensor_frame(const json& e, std::string& sn, uint32_t& fid) {
    if (!e.is_object() || !e.contains("sn") || !e["sn"].is_string() || !e.contains("frame_id") ||
        !e["frame_id"].is_number_unsigned())
        return false;
    sn = e["sn"].get<std::string>();
    fid = uint32_t(e["frame_id"].get<uint64_t>());
    return true;
}

}  // namespace

SiteIndex read_site_index(const std::string& truth_path) {
    SiteIndex index;
    std::ifstream in(truth_path);
    std::string line;
    while (std::getline(in, line)) {
        const json j = json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.is_object() || !j.contains("sensors") ||
            !j["frame_id"].is_number_unsigned())
            continue;
        const uint32_t site = uint32_t(j["frame_id"].get<uint64_t>());
        std::string sn;
        uint32_t fid = 0;
        for (const auto& e : j["sensors"])
            if (sensor_frame(e, sn, fid)) index[{sn, fid}] = site;
    }
    return index;
}

bool map_fused_frames(const std::string& tracks_path, const SiteIndex& index,
                      std::vector<TrackFrame>& tracks) {
    std::ifstream in(tracks_path);
    std::string line;
    size_t k = 0;
    bool fused = false;
    while (std::getline(in, line) && k < tracks.size()) {
        if (line.rfind("{\"class\":\"TRACKS\"", 0) != 0) continue;
        const json j = json::parse(line, nullptr, false);
        uint32_t site = kNoFrame;
        bool any = false;
        if (!j.is_discarded() && j.contains("inputs") && j["inputs"].is_array()) {
            fused = true;
            std::string sn;
            uint32_t fid = 0;
            for (const auto& e : j["inputs"]) {
                if (!sensor_frame(e, sn, fid)) continue;
                const auto it = index.find({sn, fid});
                if (it == index.end()) continue;
                site = any ? std::max(site, it->second) : it->second;
                any = true;
            }
        }
        tracks[k++].frame_id = site;
    }
    return fused;
}

}  // namespace persontrack::eval
