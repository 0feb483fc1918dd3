// Decode digest in the SDK's format: md5 of little-endian arrays, packet by packet and per scan.
#include "persontrack/ouster/digest.h"

#include <openssl/evp.h>

#include <boost/endian/conversion.hpp>
#include <cstring>
#include <stdexcept>

namespace persontrack::ouster {

struct Md5::Ctx {
    EVP_MD_CTX* ctx = nullptr;
};

Md5::Md5() : ctx_(std::make_unique<Ctx>()) {
    ctx_->ctx = EVP_MD_CTX_new();
    if (!ctx_->ctx || EVP_DigestInit_ex(ctx_->ctx, EVP_md5(), nullptr) != 1)
        throw std::runtime_error("OpenSSL: cannot initialise md5");
}
Md5::~Md5() {
    if (ctx_ && ctx_->ctx) EVP_MD_CTX_free(ctx_->ctx);
}
Md5::Md5(Md5&&) noexcept = default;
Md5& Md5::operator=(Md5&&) noexcept = default;

void Md5::update(const void* data, size_t size) {
    if (size) EVP_DigestUpdate(ctx_->ctx, data, size);
}

std::string Md5::hex() {
    unsigned char out[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    EVP_DigestFinal_ex(ctx_->ctx, out, &n);
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (unsigned i = 0; i < n; ++i) {
        s += digits[out[i] >> 4];
        s += digits[out[i] & 15];
    }
    return s;
}

namespace {

uint32_t u32(const uint8_t* p) { return boost::endian::load_little_u32(p); }

int raw_words(LidarProfile p) { return channel_layout(p).raw_words; }

// Bytes per value of each field in the digest (the smallest unsigned type holding its bits).
size_t field_bytes(const std::string& f) {
    if (f == "RANGE" || f == "RANGE2" || f.rfind("RAW32_WORD", 0) == 0) return 4;
    if (f == "SIGNAL" || f == "SIGNAL2" || f == "NEAR_IR" || f == "ZONE_MASK" || f == "R" ||
        f == "G" || f == "B")
        return 2;
    return 1;
}

void put(std::vector<uint8_t>& buf, uint64_t v, size_t bytes) {
    for (size_t i = 0; i < bytes; ++i) buf.push_back(uint8_t(v >> (8 * i)));
}

template <typename T>
std::string md5_of(const std::vector<T>& v) {
    Md5 m;
    m.update(v.data(), v.size() * sizeof(T));
    return m.hex();
}

}  // namespace

// The SDK's field names in its digest order, each with where the layout keeps it.
struct NamedField {
    const char* name;
    FieldLayout ChannelLayout::*member;
    bool in_scan;    // a LidarScan image the SDK's frame digest covers (FLAGS is not)
    bool in_packet;  // WINDOW is newer than the SDK release that made the reference digests
};
constexpr NamedField kNamedFields[] = {
    {"RANGE", &ChannelLayout::range, true, true},
    {"RANGE2", &ChannelLayout::range2, true, true},
    {"SIGNAL", &ChannelLayout::signal, true, true},
    {"SIGNAL2", &ChannelLayout::signal2, true, true},
    {"REFLECTIVITY", &ChannelLayout::reflectivity, true, true},
    {"REFLECTIVITY2", &ChannelLayout::reflectivity2, true, true},
    {"NEAR_IR", &ChannelLayout::near_ir, true, true},
    {"FLAGS", &ChannelLayout::flags, false, true},
    {"FLAGS2", &ChannelLayout::flags2, false, true},
    {"WINDOW", &ChannelLayout::window, false, false},
    {"ZONE_MASK", &ChannelLayout::zone_mask, false, true},
    {"R", &ChannelLayout::red, false, true},
    {"G", &ChannelLayout::green, false, true},
    {"B", &ChannelLayout::blue, false, true},
};

std::vector<std::string> packet_field_names(LidarProfile p) {
    const ChannelLayout& l = channel_layout(p);
    std::vector<std::string> f;
    for (const NamedField& n : kNamedFields)
        if (n.in_packet && (l.*n.member).bytes > 0) f.push_back(n.name);
    for (int i = 1; i <= raw_words(p); ++i) f.push_back("RAW32_WORD" + std::to_string(i));
    return f;
}

std::vector<std::string> scan_field_names(LidarProfile p) {
    const ChannelLayout& l = channel_layout(p);
    std::vector<std::string> f;
    for (const NamedField& n : kNamedFields)
        if (n.in_scan && (l.*n.member).bytes > 0) f.push_back(n.name);
    return f;
}

uint32_t pixel_field(LidarProfile p, const std::string& f, const uint8_t* px) {
    if (f.rfind("RAW32_WORD", 0) == 0) return u32(px + 4 * (std::stoi(f.substr(10)) - 1));
    const FieldLayout* field = field_by_name(channel_layout(p), f);
    return field ? read_field(*field, px) : 0;
}

DigestBuilder::DigestBuilder(const PacketFormat& pf)
    : pf_(pf), fields_(packet_field_names(pf.profile)), col_md5_(5), field_md5_(fields_.size()) {}

void DigestBuilder::add_packet(const uint8_t* packet) {
    const int ncols = pf_.columns_per_packet, h = pf_.pixels_per_column;
    std::vector<uint8_t> buf;
    buf.reserve(size_t(ncols) * h * 4);
    // Column headers: TIMESTAMP u64, ENCODER_COUNT u32, MEASUREMENT_ID u16, STATUS u32, FRAME_ID
    // u16.
    const size_t sizes[5] = {8, 4, 2, 4, 2};
    for (int k = 0; k < 5; ++k) {
        buf.clear();
        for (int i = 0; i < ncols; ++i) {
            const uint8_t* col = nth_col(pf_, i, packet);
            const uint64_t v = k == 0   ? col_timestamp(pf_, col)
                               : k == 1 ? col_encoder(pf_, col)
                               : k == 2 ? col_measurement_id(pf_, col)
                               : k == 3 ? col_status(pf_, col)
                                        : col_frame_id(pf_, col);
            put(buf, v, sizes[k]);
        }
        col_md5_[k].update(buf.data(), buf.size());
    }
    // Fields: an (H, columns_per_packet) array, [pixel][column].
    for (size_t f = 0; f < fields_.size(); ++f) {
        buf.clear();
        const size_t bytes = field_bytes(fields_[f]);
        for (int px = 0; px < h; ++px)
            for (int i = 0; i < ncols; ++i) {
                const uint8_t* p = nth_col(pf_, i, packet) + pf_.col_header_size +
                                   size_t(px) * pf_.channel_data_size;
                put(buf, pixel_field(pf_.profile, fields_[f], p), bytes);
            }
        field_md5_[f].update(buf.data(), buf.size());
    }
}

void DigestBuilder::add_scan(const LidarScan& s) {
    nlohmann::ordered_json j;
    j["FRAME_ID"] = std::to_string(s.frame_id);
    j["TIMESTAMP"] = md5_of(s.timestamp);
    j["STATUS"] = md5_of(std::vector<uint64_t>(s.status.begin(), s.status.end()));
    j["MEASUREMENT_ID"] = md5_of(s.measurement_id);
    // The SDK casts the per-column headers of a frame to u64 (checked against its digests).
    j["ENCODER_COUNT"] =
        md5_of(std::vector<uint64_t>(s.encoder_count.begin(), s.encoder_count.end()));
    for (const std::string& f : scan_field_names(pf_.profile)) {
        if (f == "RANGE") j[f] = md5_of(s.range);
        if (f == "RANGE2") j[f] = md5_of(s.range2);
        if (f == "SIGNAL") j[f] = md5_of(s.signal);
        if (f == "SIGNAL2") j[f] = md5_of(s.signal2);
        if (f == "REFLECTIVITY") j[f] = md5_of(s.reflectivity);
        if (f == "REFLECTIVITY2") j[f] = md5_of(s.reflectivity2);
        if (f == "NEAR_IR") j[f] = md5_of(s.near_ir);
    }
    scans_.push_back(std::move(j));
}

nlohmann::ordered_json DigestBuilder::json() {
    nlohmann::ordered_json ph;
    const char* cols[5] = {"TIMESTAMP", "ENCODER_COUNT", "MEASUREMENT_ID", "STATUS", "FRAME_ID"};
    for (int k = 0; k < 5; ++k) ph[cols[k]] = col_md5_[k].hex();
    for (size_t f = 0; f < fields_.size(); ++f) ph[fields_[f]] = field_md5_[f].hex();
    nlohmann::ordered_json out;
    out["packet_hash"] = std::move(ph);
    out["scans"] = scans_;
    return out;
}

}  // namespace persontrack::ouster
