// UDP publisher (datagram size limit, splitting) and the rotating JSONL file sink.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "persontrack/daemon/config.h"
#include "persontrack/output/file_sink.h"
#include "persontrack/output/udp_publisher.h"
#include "support/paths.h"
#include "support/udp_listener.h"

using namespace persontrack;

namespace {

perception::FrameResult frame_with_tracks(int n) {
    perception::FrameResult r;
    r.frame_id = 638;
    r.sensor_time_ns = 123456789012345ull;
    for (int i = 0; i < n; ++i) {
        perception::TrackOutput t;
        t.id = static_cast<uint32_t>(i + 1);
        t.state = perception::TrackState::Confirmed;
        t.x = 1.0f + i;
        t.y = -2.5f;
        t.z = 0.9f;
        t.width = 0.5f;
        t.length = 0.4f;
        t.height = 1.75f;
        t.points = 400 + i;
        r.tracks.push_back(t);
    }
    return r;
}

using UdpSink = pt_test::UdpListener;

}  // namespace

TEST_CASE("a small frame is one datagram, one JSON line", "[udp]") {
    UdpSink sink;
    output::UdpPublisher pub({{"127.0.0.1:" + std::to_string(sink.port)}, 1472, 1});
    pub.send_frame(frame_with_tracks(2), 1797062400000000000ull, 3.1);
    std::string d;
    REQUIRE(sink.recv(d));
    REQUIRE(d.back() == '\n');
    const auto j = nlohmann::json::parse(d);
    CHECK(j["class"] == "TRACKS");
    CHECK(j["tracks"].size() == 2);
    CHECK_FALSE(j.contains("part"));
}

TEST_CASE("a frame with many tracks is split into datagrams of at most 1472 bytes", "[udp]") {
    // Proves the size limit and that the parts together carry every track exactly once.
    UdpSink sink;
    output::UdpPublisher pub({{"127.0.0.1:" + std::to_string(sink.port)}, 1472, 1});
    pub.send_frame(frame_with_tracks(40), 1797062400000000000ull, 3.1);
    std::vector<uint32_t> ids;
    int parts = -1, seen = 0;
    std::string d;
    while ((parts < 0 || seen < parts) && sink.recv(d)) {
        CHECK(d.size() <= 1472);
        const auto j = nlohmann::json::parse(d);
        CHECK(j.begin().key() == "class");
        CHECK(j["frame_id"] == 638);
        CHECK(j["part"] == seen + 1);
        parts = j["parts"];
        for (const auto& t : j["tracks"]) ids.push_back(t["id"]);
        ++seen;
    }
    CHECK(parts > 1);
    CHECK(seen == parts);
    REQUIRE(ids.size() == 40);
    for (uint32_t i = 0; i < 40; ++i) CHECK(ids[i] == i + 1);
    CHECK(pub.counters().split_frames == 1);
}

TEST_CASE("bad UDP destinations are refused with the destination named", "[udp]") {
    CHECK_THROWS_WITH(output::UdpPublisher({{"nowhere:99"}, 1472, 1}),
                      "udp destination nowhere:99: not an IP address");
}

TEST_CASE("the file sink appends lines and rotates by size", "[file]") {
    // Proves rotation keeps every line, no file exceeds max_bytes, and only `keep` old files stay.
    const auto dir = pt_test::scratch_dir("file-sink");
    const auto path = (dir / "t.jsonl").string();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    {
        output::FileSink sink({path, 1000, 2});
        for (int i = 0; i < 50; ++i)
            REQUIRE(sink.write("{\"n\":" + std::to_string(i) + ",\"pad\":\"" +
                               std::string(80, 'z') + "\"}"));
        sink.flush();
        CHECK(sink.rotations() > 2);
    }
    CHECK(std::filesystem::exists(path + ".1"));
    CHECK(std::filesystem::exists(path + ".2"));
    CHECK_FALSE(std::filesystem::exists(path + ".3"));
    int last = -1;
    for (const auto& p : {path + ".2", path + ".1", path}) {
        CHECK(std::filesystem::file_size(p) <= 1000);
        std::ifstream in(p);
        std::string line;
        while (std::getline(in, line)) {
            const int n = nlohmann::json::parse(line)["n"];
            if (last >= 0) CHECK(n == last + 1);  // the oldest lines went with PATH.3
            last = n;
        }
    }
    CHECK(last == 49);
}

TEST_CASE("an unwritable file path is a clear error", "[file]") {
    CHECK_THROWS_WITH(output::FileSink({"/nonexistent-dir/x.jsonl", 0, 3}),
                      "/nonexistent-dir/x.jsonl: No such file or directory");
}

TEST_CASE("by default no UDP datagram exceeds 1472 bytes, however many tracks a frame has",
          "[udp]") {
    // 1472 = a 1500-byte Ethernet MTU less the IPv4 (20) and UDP (8) headers: a larger datagram
    // is sent as IP fragments and lost whole when any fragment is. Proves the default of the
    // publisher, of the daemon's config and of the shipped config/persontrack.yaml each keep a
    // 40-track frame (about 8 KB as one line) within it, by splitting into parts.
    UdpSink sink;
    const std::string dest = "127.0.0.1:" + std::to_string(sink.port);
    output::UdpPublisherOptions library;
    library.destinations = {dest};
    const auto from_config = [&](const daemon::DaemonConfig& c) {
        return output::UdpPublisherOptions{{dest},
                                           static_cast<size_t>(c.output.udp.max_datagram_bytes),
                                           c.output.udp.multicast_ttl};
    };
    const std::string shipped = (pt_test::source_dir() / "config" / "persontrack.yaml").string();
    struct Case {
        const char* name;
        output::UdpPublisherOptions options;
    };
    const Case cases[] = {
        {"UdpPublisherOptions{}", library},
        {"daemon config defaults", from_config(daemon::load_config(""))},
        {"config/persontrack.yaml", from_config(daemon::load_config(shipped))},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        output::UdpPublisher pub(c.options);
        pub.send_frame(frame_with_tracks(40), 1797062400000000000ull, 3.1);
        size_t largest = 0, tracks = 0;
        int datagrams = 0;
        std::string d;
        while (datagrams < int(pub.counters().datagrams) && sink.recv(d)) {
            largest = std::max(largest, d.size());
            tracks += nlohmann::json::parse(d)["tracks"].size();
            ++datagrams;
        }
        CHECK(datagrams > 1);  // the frame did need splitting
        CHECK(tracks == 40);
        CHECK(largest <= 1472);
        CHECK(largest > 1000);  // parts are filled, not one track each
    }
}

TEST_CASE("the file sink writes its header first in every file, also after rotation", "[file]") {
    // Proves a reader of PATH or of any PATH.N learns the stream's VERSION from its first line,
    // that a new header is written at once, and that a file holding only the header takes a
    // line longer than max_bytes instead of rotating for ever.
    const auto dir = pt_test::scratch_dir("file-header");
    const auto path = (dir / "h.jsonl").string();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string v1 = R"({"class":"VERSION","n":1})", v2 = R"({"class":"VERSION","n":2})";
    {
        output::FileSink sink({path, 600, 3, v1});
        for (int i = 0; i < 12; ++i)
            REQUIRE(sink.write("{\"n\":" + std::to_string(i) + ",\"pad\":\"" +
                               std::string(80, 'z') + "\"}"));
        CHECK(sink.rotations() >= 2);
        sink.set_header(v2);
        sink.set_header(v2);                         // unchanged: nothing written
        REQUIRE(sink.write(std::string(900, 'x')));  // alone past max_bytes
        REQUIRE(sink.write("{\"n\":\"last\"}"));
    }
    auto lines = [](const std::string& p) {
        std::ifstream in(p);
        std::vector<std::string> out;
        for (std::string l; std::getline(in, l);) out.push_back(l);
        return out;
    };
    for (const auto& p : {path + ".3", path + ".2", path + ".1"}) {
        INFO(p);
        const auto l = lines(p);
        REQUIRE(l.size() >= 2);
        CHECK((l.front() == v1 || l.front() == v2));
    }
    const auto now = lines(path);
    REQUIRE(now.size() == 2);
    CHECK(now[0] == v2);
    CHECK(now[1] == "{\"n\":\"last\"}");
    CHECK(lines(path + ".2").back() == v2);  // the new header went to the open file at once
    const auto alone = lines(path + ".1");
    REQUIRE(alone.size() == 2);  // the long line: in a file of its own, no second rotation
    CHECK(alone[0] == v2);
    CHECK(alone[1] == std::string(900, 'x'));
}
