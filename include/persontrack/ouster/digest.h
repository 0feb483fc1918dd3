// The Ouster SDK's decode digest (python/src/ouster/sdk/core/_digest.py): md5 per field of the
// raw packets and of each decoded scan, so any capture can be checked against the SDK.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/packet_format.h"

namespace persontrack::ouster {

// Incremental md5 on OpenSSL's EVP API.
class Md5 {
public:
    Md5();
    ~Md5();
    Md5(Md5&&) noexcept;
    Md5& operator=(Md5&&) noexcept;
    void update(const void* data, size_t size);
    std::string hex();  // finishes; the object is then spent
private:
    struct Ctx;
    std::unique_ptr<Ctx> ctx_;
};

// Channel fields of a profile in the SDK's names, in the digest's key order
// (e.g. RANGE, SIGNAL, REFLECTIVITY, NEAR_IR, FLAGS, RAW32_WORD1...).
std::vector<std::string> packet_field_names(LidarProfile profile);
// Fields present in a decoded scan of this profile (no FLAGS, no raw words).
std::vector<std::string> scan_field_names(LidarProfile profile);
// One channel field of one pixel block, as the SDK's FieldInfo::get would return it.
uint32_t pixel_field(LidarProfile profile, const std::string& field, const uint8_t* px);

class DigestBuilder {
public:
    explicit DigestBuilder(const PacketFormat& pf);
    // A lidar packet of the format's size; others must be filtered out by the caller.
    void add_packet(const uint8_t* packet);
    void add_scan(const LidarScan& scan);
    // {"packet_hash": {...}, "scans": [...]}, keys in the SDK files' order.
    nlohmann::ordered_json json();

private:
    PacketFormat pf_;
    std::vector<std::string> fields_;
    std::vector<Md5> col_md5_;    // TIMESTAMP, ENCODER_COUNT, MEASUREMENT_ID, STATUS, FRAME_ID
    std::vector<Md5> field_md5_;  // one per packet field
    nlohmann::ordered_json scans_ = nlohmann::ordered_json::array();
};

}  // namespace persontrack::ouster
