// Hostile input into the batcher: random datagrams at 10x the sensor's packet rate interleaved
// with the real stream. Every real frame must still be assembled whole and tracked as in the
// clean run, every foreign datagram counted, and the batcher's memory must stay flat.
#include <malloc.h>

#include <catch2/catch.hpp>
#include <random>

#include "fault_harness.h"
#include "persontrack/ouster/scan_batcher.h"

using namespace pt_rel;

namespace {

const Recording& rec() { return baseline(); }

// Random datagrams of random sizes up to a jumbo frame, plus truncated and oversized copies of
// the real packet. A foreign datagram of exactly the lidar packet size cannot be told from the
// sensor's by content (LEGACY has no CRC): that is what the daemon's source filter is for.
struct Garbage {
    std::mt19937 rng{42};
    std::vector<uint8_t> buf = std::vector<uint8_t>(9000);
    uint64_t sent = 0;
    void feed(size_t lidar_size, const std::vector<uint8_t>& real, const Feed& out) {
        std::uniform_int_distribution<size_t> any(0, buf.size());
        for (int k = 0; k < 10; ++k) {
            size_t n = any(rng);
            if (k == 0) {  // a near miss of the real packet: same bytes, size off by a little
                n = real.size() + size_t(int(rng() % 33) - 16);
                std::copy(real.begin(), real.begin() + long(std::min(n, real.size())), buf.begin());
            } else {
                for (size_t i = 0; i < n; ++i) buf[i] = uint8_t(rng());
            }
            if (n == lidar_size) ++n;
            out(buf.data(), n);
            ++sent;
        }
    }
};

}  // namespace

TEST_CASE("hostile: 10x random datagrams interleaved, every real frame still assembled") {
    const Recording& r = rec();
    const size_t lidar_size = r.packets.front().bytes.size();
    const Run& clean = clean_baseline();
    Garbage g;
    const Run hostile = run(r, r.packets, [&](size_t i, const Feed& feed) {
        g.feed(lidar_size, r.packets[i].bytes, feed);
    });
    CHECK(g.sent == 10 * r.packets.size());
    CHECK(hostile.counters.wrong_size == g.sent);  // every foreign datagram counted, none used
    CHECK(hostile.counters.complete_scans == uint64_t(r.frames));
    CHECK(hostile.counters.lost_columns == 0);
    CHECK(hostile.processed.size() == size_t(r.frames));
    const std::set<int> all = clean_parts(r, {}, 0);
    const eval::Metrics a = score_on(r, clean, all), b = score_on(r, hostile, all);
    // The scans are the clean ones, so the tracking is identical, not just close.
    CHECK(a.tp == b.tp);
    CHECK(a.fp == b.fp);
    CHECK(a.fn == b.fn);
    CHECK(a.id_switches == b.id_switches);
}

TEST_CASE("hostile: the batcher's heap stays flat under the flood") {
    const Recording& r = rec();
    const size_t lidar_size = r.packets.front().bytes.size();
    ouster::ScanBatcher batcher(r.info);
    ouster::LidarScan out;
    Garbage g;
    size_t scans = 0;
    const Feed feed = [&](const uint8_t* d, size_t n) { scans += batcher.add(d, n, out); };
    size_t warm = 0;
    for (size_t i = 0; i < r.packets.size(); ++i) {
        // Heap in use once the batcher's two slots and the caller's scan exist (after frame 5).
        if (r.packets[i].frame == 5 && warm == 0) warm = mallinfo2().uordblks;
        g.feed(lidar_size, r.packets[i].bytes, feed);
        feed(r.packets[i].bytes.data(), r.packets[i].bytes.size());
    }
    const size_t end = mallinfo2().uordblks;
    CHECK(scans == size_t(r.frames));  // a scan goes out on its last column
    INFO("heap after warm-up " << warm << " B, at end " << end << " B");
    CHECK(end <= warm + 64 * 1024);  // no per-datagram or per-frame growth
}
