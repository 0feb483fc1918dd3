// IPv4 reassembly: per-datagram 8-byte block coverage; memory bounded by count and bytes.
#include "persontrack/io/ipv4_reassembler.h"

#include <algorithm>
#include <cstring>

namespace persontrack::io {

namespace {
constexpr size_t kMaxIpPayload = 65535 - 20;
}

Ipv4Reassembler::Ipv4Reassembler(ReassemblyLimits limits) : limits_(limits) {}

void Ipv4Reassembler::drop(size_t i) {
    bytes_ -= sets_[i].data.size();
    sets_.erase(sets_.begin() + std::ptrdiff_t(i));
}

void Ipv4Reassembler::clear() {
    dropped_ += sets_.size();
    sets_.clear();
    bytes_ = 0;
}

void Ipv4Reassembler::discard(size_t i) {
    drop(i);
    ++dropped_;
}

// Expire by capture time so a replay behaves the same at any speed.
void Ipv4Reassembler::expire(uint64_t now_ns) {
    for (size_t i = 0; i < sets_.size();) {
        if (now_ns > sets_[i].first_ns + limits_.timeout_ns)
            discard(i);
        else
            ++i;
    }
}

// The open datagram the fragment belongs to, opened (evicting the oldest when full) if none.
size_t Ipv4Reassembler::find_or_open(const Ipv4Fragment& f) {
    for (size_t k = 0; k < sets_.size(); ++k) {
        const Set& s = sets_[k];
        if (s.id == f.id && s.src_ip == f.src_ip && s.dst_ip == f.dst_ip &&
            s.protocol == f.protocol)
            return k;
    }
    if (sets_.size() >= limits_.max_datagrams) discard(0);  // the oldest
    sets_.push_back(Set{f.src_ip, f.dst_ip, f.id, f.protocol, f.time_ns, 0, 0, {}, {}});
    return sets_.size() - 1;
}

// Whether a fragment ending at `end` agrees with the datagram's end (known from its last
// fragment); the last fragment sets it.
bool Ipv4Reassembler::consistent_end(Set& s, const Ipv4Fragment& f, size_t end) const {
    if (!f.more_fragments) {
        if ((s.total != 0 && s.total != end) || end < s.data.size())
            return false;  // two different ends, or data already past this end
        s.total = end;
        return true;
    }
    return s.total == 0 || end <= s.total;
}

// Grows datagram k's buffer to `end` within max_bytes, evicting the oldest others first;
// false (k dropped) when it cannot fit. k follows its datagram as others are dropped.
bool Ipv4Reassembler::make_room(size_t& k, size_t end) {
    if (end <= sets_[k].data.size()) return true;
    const size_t grow = end - sets_[k].data.size();
    while (bytes_ + grow > limits_.max_bytes && sets_.size() > 1) {
        const size_t victim = (k == 0) ? 1 : 0;  // evict the oldest other datagram
        discard(victim);
        if (victim < k) --k;
    }
    if (bytes_ + grow > limits_.max_bytes) {
        discard(k);
        return false;
    }
    Set& t = sets_[k];
    t.data.resize(end);
    t.blocks.resize((end + 7) / 8, 0);
    bytes_ += grow;
    return true;
}

bool Ipv4Reassembler::add(const Ipv4Fragment& f, std::vector<uint8_t>& out) {
    const size_t end = f.offset + f.size;
    // Non-final fragments carry whole 8-byte blocks; nothing may pass the IPv4 size limit.
    if (end > kMaxIpPayload || (f.more_fragments && (f.size == 0 || f.size % 8 != 0)) ||
        f.offset % 8 != 0) {
        ++malformed_;
        return false;
    }
    expire(f.time_ns);
    size_t k = find_or_open(f);
    if (!consistent_end(sets_[k], f, end)) {
        ++malformed_;
        discard(k);
        return false;
    }
    if (!make_room(k, end)) return false;
    Set& t = sets_[k];
    if (f.size) std::memcpy(t.data.data() + f.offset, f.data, f.size);
    for (size_t b = f.offset / 8; b < (end + 7) / 8; ++b) {
        if (!t.blocks[b]) {
            t.blocks[b] = 1;
            ++t.covered_blocks;
        }
    }
    if (t.total == 0 || t.covered_blocks != (t.total + 7) / 8) return false;
    const size_t held = t.data.size();
    out.swap(t.data);
    out.resize(t.total);
    bytes_ -= held;
    sets_.erase(sets_.begin() + std::ptrdiff_t(k));
    return true;
}

}  // namespace persontrack::io
