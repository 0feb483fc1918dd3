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

bool Ipv4Reassembler::add(const Ipv4Fragment& f, std::vector<uint8_t>& out) {
    const size_t end = f.offset + f.size;
    // Non-final fragments carry whole 8-byte blocks; nothing may pass the IPv4 size limit.
    if (end > kMaxIpPayload || (f.more_fragments && (f.size == 0 || f.size % 8 != 0)) ||
        f.offset % 8 != 0) {
        ++malformed_;
        return false;
    }
    // Expire by capture time so a replay behaves the same at any speed.
    for (size_t i = 0; i < sets_.size();) {
        if (f.time_ns > sets_[i].first_ns + limits_.timeout_ns) {
            drop(i);
            ++dropped_;
        } else {
            ++i;
        }
    }
    size_t k = 0;
    for (; k < sets_.size(); ++k) {
        const Set& s = sets_[k];
        if (s.id == f.id && s.src_ip == f.src_ip && s.dst_ip == f.dst_ip &&
            s.protocol == f.protocol)
            break;
    }
    if (k == sets_.size()) {
        if (sets_.size() >= limits_.max_datagrams) {
            drop(0);  // the oldest
            ++dropped_;
            k = sets_.size();
        }
        Set s{f.src_ip, f.dst_ip, f.id, f.protocol, f.time_ns, 0, 0, {}, {}};
        sets_.push_back(std::move(s));
        k = sets_.size() - 1;
    }
    Set& s = sets_[k];
    if (!f.more_fragments) {
        if ((s.total != 0 && s.total != end) || end < s.data.size()) {
            ++malformed_;  // two different ends, or data already past this end
            drop(k);
            ++dropped_;
            return false;
        }
        s.total = end;
    } else if (s.total != 0 && end > s.total) {
        ++malformed_;
        drop(k);
        ++dropped_;
        return false;
    }
    if (end > s.data.size()) {
        const size_t grow = end - s.data.size();
        while (bytes_ + grow > limits_.max_bytes && sets_.size() > 1) {
            const size_t victim = (k == 0) ? 1 : 0;  // evict the oldest other datagram
            drop(victim);
            ++dropped_;
            if (victim < k) --k;
        }
        if (bytes_ + grow > limits_.max_bytes) {
            drop(k);
            ++dropped_;
            return false;
        }
        Set& t = sets_[k];
        t.data.resize(end);
        t.blocks.resize((end + 7) / 8, 0);
        bytes_ += grow;
    }
    Set& t = sets_[k];
    if (f.size) std::memcpy(t.data.data() + f.offset, f.data, f.size);
    for (size_t b = f.offset / 8; b < (end + 7) / 8; ++b) {
        if (!t.blocks[b]) {
            t.blocks[b] = 1;
            ++t.covered_blocks;
        }
    }
    if (t.total != 0 && t.covered_blocks == (t.total + 7) / 8) {
        const size_t held = t.data.size();
        out.swap(t.data);
        out.resize(t.total);
        bytes_ -= held;
        sets_.erase(sets_.begin() + std::ptrdiff_t(k));
        return true;
    }
    return false;
}

}  // namespace persontrack::io
