// `persontrack fuse --file SERIAL=PATH ...`: recorded streams (daemon files, `persontrack
// replay` output) fused offline. A line's `time` is taken as the moment it was received, so
// the result is the same on every run; latency_ms is 0.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>

#include "persontrack/fusion/fuse_runner.h"

namespace persontrack::fusion {
namespace {

// "2026-12-12T08:01:40.999Z" -> Unix seconds; false for anything else.
bool iso_seconds(const std::string& line, double& out) {
    const size_t k = line.find("\"time\":\"");
    if (k == std::string::npos) return false;
    int y, mo, d, h, mi, s, ms;
    if (std::sscanf(line.c_str() + k + 8, "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ", &y, &mo, &d, &h, &mi, &s,
                    &ms) != 7)
        return false;
    std::tm tm{};
    tm.tm_year = y - 1900, tm.tm_mon = mo - 1, tm.tm_mday = d;
    tm.tm_hour = h, tm.tm_min = mi, tm.tm_sec = s;
    out = double(timegm(&tm)) + ms * 1e-3;
    return true;
}

struct Timed {
    double t;
    size_t file, line;
    InLine in;
};

std::vector<Timed> read_all(const std::vector<std::pair<std::string, std::string>>& files) {
    std::vector<Timed> all;
    for (size_t i = 0; i < files.size(); ++i) {
        std::ifstream f(files[i].second, std::ios::binary);
        if (!f) throw std::runtime_error(files[i].second + ": cannot open for reading");
        const std::string key = "file:" + files[i].first;
        // A replay file has no VERSION: the serial given with it names the sensor.
        all.push_back({-1e300,
                       i,
                       0,
                       {key, "",
                        "{\"class\":\"VERSION\",\"sensor_sn\":\"" + files[i].first +
                            "\",\"frame\":\"sensor\"}",
                        0}});
        std::string text;
        size_t n = 0;
        double last = -1e300;
        while (std::getline(f, text)) {
            ++n;
            double t = last;
            if (text.rfind("{\"class\":\"TRACKS\"", 0) == 0 && iso_seconds(text, t)) last = t;
            all.push_back({t, i, n, {key, "", std::move(text), 0}});
        }
    }
    std::stable_sort(all.begin(), all.end(), [](const Timed& a, const Timed& b) {
        return a.t < b.t || (a.t == b.t && a.file < b.file);
    });
    return all;
}

}  // namespace

int run_fuse_files(FuseRunner& runner,
                   const std::vector<std::pair<std::string, std::string>>& files) {
    runner.live = false;
    const std::vector<Timed> all = read_all(files);
    double first = 0, last = 0;
    for (const auto& l : all)
        if (l.t > -1e299) first = first == 0 ? l.t : std::min(first, l.t);
    for (const auto& l : all) {
        const double t = l.t < -1e299 ? first : l.t;
        runner.tick(t);
        runner.on_line(l.in, t);
        last = std::max(last, t);
    }
    runner.tick(last + 0.1);
    return 0;
}

}  // namespace persontrack::fusion
