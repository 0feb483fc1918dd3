// The breakdown's bins (one table: make_breakdown) and the per-person facts it bins by.
#include "persontrack/eval/breakdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace persontrack::eval {

int Axis::bin(double v) const {
    int k = -1;
    for (size_t i = 0; i < lower.size(); ++i)
        if (v >= lower[i]) k = int(i);
    return k;
}

std::string Axis::label(size_t i) const {
    auto n = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return std::string(buf);
    };
    return i + 1 < lower.size() ? n(lower[i]) + "-" + n(lower[i + 1]) : n(lower[i]) + "+";
}

Breakdown make_breakdown() {
    Breakdown b;
    b.range = {"range_m", {0, 3, 6, 10, 15, 20, 30}, true, {}};
    b.points = {"points", {20, 30, 50, 100, 200}, false, {}};
    b.height = {"height_m", {0, 1.2, 1.4, 1.6, 1.8}, false, {}};
    b.speed = {"speed_mps", {0, 0.2, 1.0, 2.0, 3.0}, false, {}};
    for (Axis* a : b.axes()) a->bins.assign(a->lower.size(), {});
    return b;
}

namespace {

struct Sample {
    const TruthFrame* frame;
    size_t index;  // into frame->persons
    double t, x, y;
};

// Speed at each sample: displacement between the samples about 0.5 s before and after it
// (the truth box's centre sways with the gait; over a second that averages out).
void speeds_of(const std::vector<Sample>& s, PersonFacts& out) {
    size_t lo = 0, hi = 0;
    for (size_t i = 0; i < s.size(); ++i) {
        while (lo < i && s[i].t - s[lo + 1].t >= 0.5) ++lo;
        while (hi + 1 < s.size() && s[hi].t - s[i].t < 0.5) ++hi;
        hi = std::max(hi, i);
        const double dt = s[hi].t - s[lo].t;
        const double v = dt > 0 ? std::hypot(s[hi].x - s[lo].x, s[hi].y - s[lo].y) / dt : 0.0;
        out.speed[s[i].frame][s[i].index] = v;
    }
}

}  // namespace

PersonFacts person_facts(const std::vector<TruthFrame>& truth) {
    PersonFacts f;
    std::map<int, std::vector<Sample>> by_id;
    for (const TruthFrame& fr : truth) {
        f.speed[&fr].assign(fr.persons.size(), 0.0);
        for (size_t i = 0; i < fr.persons.size(); ++i) {
            const TruthObject& p = fr.persons[i];
            by_id[p.id].push_back({&fr, i, fr.sensor_time_ns * 1e-9, p.x, p.y});
            double& s = f.stature[p.id];
            s = std::max(s, p.height);
        }
    }
    for (const auto& [id, samples] : by_id) speeds_of(samples, f);
    return f;
}

void count_person(Breakdown& b, const TruthObject& p, double speed, double stature, bool matched) {
    const double values[] = {std::hypot(p.x, p.y), double(p.points), stature, speed};
    const auto axes = b.axes();
    for (size_t a = 0; a < axes.size(); ++a) {
        const int k = axes[a]->bin(values[a]);
        if (k < 0) continue;
        BinCount& c = axes[a]->bins[size_t(k)];
        ++(matched ? c.tp : c.fn);
    }
}

void count_false_track(Breakdown& b, double x, double y) {
    const int k = b.range.bin(std::hypot(x, y));
    if (k >= 0) ++b.range.bins[size_t(k)].fp;
}

}  // namespace persontrack::eval
