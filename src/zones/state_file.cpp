// Atomic save and restore of the zone totals (state_file.h).
#include "persontrack/zones/state_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "persontrack/output/track_json.h"

namespace persontrack::zones {
namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw StateFileError(path + ": " + what +
                         (errno ? std::string(": ") + std::strerror(errno) : ""));
}

void write_all(int fd, const std::string& text, const std::string& path) {
    size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ::close(fd);
            fail(path, "cannot write");
        }
        done += size_t(n);
    }
}

void fsync_dir(const std::string& path) {
    const std::string dir = std::filesystem::path(path).parent_path().string();
    const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0) return;  // the rename happened; only its durability is less sure
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

std::string totals_text(const ZoneSet& zones, const ZoneState& state, uint64_t host_time_ns) {
    Json j;
    j["format"] = "persontrack-zone-totals";
    j["version"] = 1;
    j["saved"] = output::iso_time(host_time_ns);
    Json list = Json::array();
    for (size_t i = 0; i < zones.zones.size(); ++i) {
        const ZoneCounts& c = state.total[i];
        list.push_back({{"zone", zones.zones[i].name},
                        {"kind", to_string(zones.zones[i].kind)},
                        {"entries", c.entries},
                        {"exits", c.exits},
                        {"visits", c.visits},
                        {"dwell_sum_s", c.dwell_sum_s},
                        {"occupancy", occupancy(state, i)}});
    }
    j["zones"] = std::move(list);
    return j.dump() + "\n";
}

void save_totals(const std::string& path, const ZoneSet& zones, const ZoneState& state,
                 uint64_t host_time_ns) {
    write_atomically(path, totals_text(zones, state, host_time_ns));
}

void write_atomically(const std::string& path, const std::string& text) {
    errno = 0;
    const std::string tmp = path + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
    if (fd < 0) fail(tmp, "cannot create");
    write_all(fd, text, tmp);
    if (::fsync(fd) != 0) {
        ::close(fd);
        fail(tmp, "cannot fsync");
    }
    ::close(fd);
    if (::rename(tmp.c_str(), path.c_str()) != 0) fail(path, "cannot rename " + tmp + " to it");
    fsync_dir(path);
}

int restore_totals(const std::string& path, const ZoneSet& zones, ZoneState& state,
                   std::vector<int64_t>* occupancy_at_save) {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || st.type() == std::filesystem::file_type::not_found) return 0;
    errno = 0;
    if (st.type() != std::filesystem::file_type::regular)
        throw StateFileError(path + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return 0;
    std::ostringstream text;
    text << in.rdbuf();
    errno = 0;
    int restored = 0;
    std::vector<ZoneCounts> total = state.total;  // all or nothing
    std::vector<int64_t> occupancy(zones.zones.size(), -1);
    try {
        const Json j = Json::parse(text.str());
        if (j.value("format", "") != "persontrack-zone-totals")
            throw StateFileError(path + ": not a persontrack zone totals file");
        for (const auto& z : j.at("zones"))
            for (size_t i = 0; i < zones.zones.size(); ++i)
                if (z.at("zone") == zones.zones[i].name &&
                    z.at("kind") == to_string(zones.zones[i].kind)) {
                    ZoneCounts& c = total[i];
                    c.entries = z.at("entries").get<int64_t>();
                    c.exits = z.at("exits").get<int64_t>();
                    c.visits = z.at("visits").get<int64_t>();
                    c.dwell_sum_s = z.at("dwell_sum_s").get<double>();
                    occupancy[i] =
                        z.value("occupancy", int64_t(-1));  // files written before it had none
                    ++restored;
                }
    } catch (const nlohmann::json::exception& e) {
        throw StateFileError(path + ": unreadable zone totals: " + e.what());
    }
    state.total = std::move(total);
    if (occupancy_at_save) *occupancy_at_save = std::move(occupancy);
    return restored;
}

}  // namespace persontrack::zones
