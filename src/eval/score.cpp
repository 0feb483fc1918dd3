// Per-frame Hungarian matching of tracks to truth persons and the counts behind every metric.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>

#include "persontrack/eval/metrics.h"
#include "persontrack/numeric.h"
#include "persontrack/perception/assignment.h"

namespace persontrack::eval {
namespace {

// Lexicographic cost tiers (see metrics.h) for k possible pairs: each tier outweighs the sum of
// everything below it, so the solver first maximises matches (the gate), then visible-person
// matches, then continuing pairs, then minimises distance.
struct Tiers {
    float new_pair, hidden, gate;
    Tiers(int k, double gate_m) {
        new_pair = float(gate_m * k + 1.0);
        hidden = float((new_pair + gate_m) * k + 1.0);
        gate = hidden + new_pair + float(gate_m);
    }
};

// 16-bit sensor frame ids wrap; extend them to a monotonic counter from a reference.
struct Unwrapper {
    int64_t ext = 0;
    uint32_t raw = 0;
    bool started = false;
    int64_t operator()(uint32_t id) {
        if (!started || id > 0xffff || raw > 0xffff) {  // ids wider than 16 bits: take as they are
            started = true;
            raw = id;
            ext = id;
            return ext;
        }
        int32_t d = static_cast<int32_t>((id - raw) & 0xffff);
        if (d >= 0x8000) d -= 0x10000;
        ext += d;
        raw = id;
        return ext;
    }
};

double bev(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }

bool scored_state(const std::string& s, const ScoreParams& p) {
    return s == "confirmed" || (p.count_coasting && s == "coasting");
}

double ratio(double num, double den, double if_empty) { return den > 0 ? num / den : if_empty; }

}  // namespace

double Metrics::accuracy() const { return ratio(double(tp), double(gt_visible), 1.0); }
double Metrics::table_accuracy() const { return ratio(double(tp), double(tp + fp + fn), 1.0); }
double Metrics::precision() const { return ratio(double(tp), double(tp + fp), 1.0); }
double Metrics::recall() const { return ratio(double(tp), double(tp + fn), 1.0); }
double Metrics::f1() const {
    const double p = precision(), r = recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}
double Metrics::mota() const {
    return 1.0 - double(fn + fp + id_switches) / double(std::max<int64_t>(gt_visible, 1));
}
double Metrics::person_minutes() const { return fps > 0 ? double(gt_visible) / fps / 60.0 : 0.0; }
double Metrics::motp() const { return ratio(distance_sum, double(tp), 0.0); }
double Metrics::frequency() const {
    return ratio(double(processed_frames), double(truth_frames), 0.0);
}

namespace {

// What carries from one scored frame to the next.
struct Carry {
    std::map<int, PersonScore> persons;           // by truth id
    std::unordered_map<int, int64_t> last_track;  // person -> track id at its last match
    std::unordered_map<int64_t, int> prev_pair;   // track id -> person id, previous scored frame
    std::set<int> prev_visible_matched;           // persons matched while visible, previous frame
    std::set<int64_t> all_tracks, person_tracks, mover_tracks, duplicate_tracks;
    std::vector<double> latencies;
    int64_t scored_index = 0;
    const PersonFacts* facts = nullptr;  // with ScoreParams::breakdown
};

// One scored frame: its scored tracks (rows) and truth persons (columns).
struct Frame {
    const TruthFrame& gt;
    std::vector<const TrackObject*> trk;
    std::vector<char> vis;  // per person: visible and with enough returns
    std::vector<int> track_of_person;
    std::unordered_map<int64_t, int> pairs;  // track id -> person id matched this frame
    std::set<int> visible_matched;
};

// Index of the truth by extended frame id; `ku` is left at the same reference for the tracks.
std::map<int64_t, const TruthFrame*> index_truth(const std::vector<TruthFrame>& truth,
                                                 Unwrapper& ku) {
    std::map<int64_t, const TruthFrame*> by_id;
    Unwrapper tu;
    for (const auto& f : truth) by_id.emplace(tu(f.frame_id), &f);
    if (!truth.empty()) ku(truth.front().frame_id);
    return by_id;
}

// Frame rate from the truth's sensor times, for the thesis's Hz figure.
double truth_fps(const std::vector<TruthFrame>& truth) {
    if (truth.size() < 2 || truth.back().sensor_time_ns <= truth.front().sensor_time_ns) return 0;
    const double span_s = (truth.back().sensor_time_ns - truth.front().sensor_time_ns) * 1e-9;
    return double(truth.size() - 1) / span_s;
}

std::vector<const TrackObject*> scored_tracks(const TrackFrame& tf, const ScoreParams& p,
                                              Metrics& m, Carry& k) {
    std::vector<const TrackObject*> trk;
    for (const auto& t : tf.tracks)
        if (scored_state(t.state, p)) trk.push_back(&t);
    m.scored_track_frames += static_cast<int64_t>(trk.size());
    for (const auto* t : trk) k.all_tracks.insert(t->id);
    return trk;
}

// Counts every listed person (present, visible) and says which are visible.
std::vector<char> count_persons(const TruthFrame& gt, const ScoreParams& p, Metrics& m, Carry& k) {
    const auto& ppl = gt.persons;
    std::vector<char> vis(ppl.size());
    for (size_t j = 0; j < ppl.size(); ++j) {
        vis[j] = ppl[j].visible && ppl[j].points >= p.min_points;
        PersonScore& ps = k.persons[ppl[j].id];
        ps.id = ppl[j].id;
        ++ps.present;
        ++m.gt_present;
        if (vis[j]) {
            ++ps.visible;
            ++m.gt_visible;
            if (ps.first_visible_frame < 0) ps.first_visible_frame = k.scored_index;
        }
    }
    return vis;
}

// The Hungarian assignment of tracks to persons under the tiered costs; -1 where unmatched.
std::vector<int> assign(const Frame& f, const ScoreParams& p, const Carry& k) {
    const auto& ppl = f.gt.persons;
    const int R = static_cast<int>(f.trk.size()), C = static_cast<int>(ppl.size());
    const Tiers tier(std::min(R, C), p.gate_m);
    std::vector<float> cost(size_t(R) * C);
    for (int r = 0; r < R; ++r) {
        for (int c = 0; c < C; ++c) {
            const double d = bev(f.trk[r]->x, f.trk[r]->y, ppl[c].x, ppl[c].y);
            float cst = float(d);
            if (!f.vis[c]) cst += tier.hidden;
            auto pp = k.prev_pair.find(f.trk[r]->id);
            if (pp == k.prev_pair.end() || pp->second != ppl[c].id) cst += tier.new_pair;
            cost[size_t(r) * C + c] = d > p.gate_m ? 2 * tier.gate : cst;
        }
    }
    // The perception layer's Hungarian solver: one implementation for tracker and scorer.
    return perception::assign_hungarian(cost, R, C, tier.gate);
}

using Note = std::function<void(const char*, int, int64_t, double, double)>;

// TP (visible) and hidden matches, ID switches.
void score_matches(Frame& f, const std::vector<int>& assignment, const ScoreParams& p, Metrics& m,
                   Carry& k, const Note& note) {
    const auto& ppl = f.gt.persons;
    f.track_of_person.assign(ppl.size(), -1);
    for (int r = 0; r < static_cast<int>(f.trk.size()); ++r) {
        const int c = assignment[r];
        if (c < 0) continue;
        const TrackObject& t = *f.trk[r];
        const double d = bev(t.x, t.y, ppl[c].x, ppl[c].y);
        if (d > p.gate_m) continue;  // float rounding at the gate edge
        f.track_of_person[c] = r;
        f.pairs[t.id] = ppl[c].id;
        k.person_tracks.insert(t.id);
        PersonScore& ps = k.persons[ppl[c].id];
        auto last = k.last_track.find(ppl[c].id);
        if (last != k.last_track.end() && last->second != t.id) {
            ++ps.id_switches;
            ++m.id_switches;
            note("IDSW", ppl[c].id, t.id, ppl[c].x, ppl[c].y);
        }
        k.last_track[ppl[c].id] = t.id;
        if (f.vis[c]) {
            ++m.tp;
            ++ps.matched;
            m.distance_sum += d;
            f.visible_matched.insert(ppl[c].id);
            if (ps.first_match_frame < 0) ps.first_match_frame = k.scored_index;
        } else {
            ++m.hidden_matches;
        }
    }
}

// FN for unmatched visible persons (a loss when matched in the previous frame), FP for
// unmatched tracks (and whether they sit on a mover).
void score_misses(const Frame& f, const ScoreParams& p, Metrics& m, Carry& k, const Note& note) {
    const auto& ppl = f.gt.persons;
    for (size_t c = 0; c < ppl.size(); ++c) {
        if (!f.vis[c] || f.track_of_person[c] >= 0) continue;
        ++m.fn;
        note("FN", ppl[c].id, 0, ppl[c].x, ppl[c].y);
        if (k.prev_visible_matched.count(ppl[c].id)) {
            ++m.track_losses;
            ++k.persons[ppl[c].id].losses;
            note("LOSS", ppl[c].id, 0, ppl[c].x, ppl[c].y);
        }
    }
    for (const TrackObject* t : f.trk) {
        if (f.pairs.count(t->id)) continue;
        ++m.fp;
        note("FP", 0, t->id, t->x, t->y);
        for (size_t c = 0; c < ppl.size(); ++c)
            if (f.track_of_person[c] >= 0 && bev(t->x, t->y, ppl[c].x, ppl[c].y) <= p.gate_m) {
                ++m.duplicates;
                k.duplicate_tracks.insert(t->id);
                break;
            }
        for (const auto& mv : f.gt.movers) {
            if (bev(t->x, t->y, mv.x, mv.y) <= p.gate_m) {
                ++m.mover_false_frames;
                k.mover_tracks.insert(t->id);
                break;
            }
        }
    }
}

// Each visible person-frame as TP or FN, each unmatched track as FP, into the breakdown's bins.
void count_breakdown(const Frame& f, const PersonFacts& facts, Breakdown& b) {
    const auto& ppl = f.gt.persons;
    const std::vector<double>& speed = facts.speed.at(&f.gt);
    for (size_t c = 0; c < ppl.size(); ++c)
        if (f.vis[c])
            count_person(b, ppl[c], speed[c], facts.stature.at(ppl[c].id),
                         f.track_of_person[c] >= 0);
    for (const TrackObject* t : f.trk)
        if (!f.pairs.count(t->id)) count_false_track(b, t->x, t->y);
}

void score_frame(const TrackFrame& tf, const TruthFrame& gt, const ScoreParams& p, Metrics& m,
                 Carry& k) {
    ++m.processed_frames;
    const Note note = [&](const char* kind, int person, int64_t track, double x, double y) {
        if (p.record_events) m.events.push_back({gt.frame_id, kind, person, track, x, y});
    };
    k.latencies.push_back(tf.latency_ms);
    Frame f{gt, scored_tracks(tf, p, m, k), count_persons(gt, p, m, k), {}, {}, {}};
    score_matches(f, assign(f, p, k), p, m, k, note);
    score_misses(f, p, m, k, note);
    if (k.facts) count_breakdown(f, *k.facts, m.breakdown);
    k.prev_pair = std::move(f.pairs);
    k.prev_visible_matched = std::move(f.visible_matched);
    ++k.scored_index;
}

// Per-track and per-person totals and the latency figures once every frame is scored.
void summarise(Carry& k, Metrics& m) {
    m.track_ids = static_cast<int64_t>(k.all_tracks.size());
    m.mover_false_tracks = static_cast<int64_t>(k.mover_tracks.size());
    for (int64_t id : k.all_tracks)
        if (!k.person_tracks.count(id)) ++m.false_track_ids;
    m.duplicate_track_ids = int64_t(k.duplicate_tracks.size());
    for (auto& [id, ps] : k.persons) m.persons.push_back(ps);
    const std::vector<double>& lat = k.latencies;
    if (!lat.empty()) {
        m.latency_median_ms = median(lat);
        m.latency_max_ms = *std::max_element(lat.begin(), lat.end());
    }
}

}  // namespace

Metrics score(const std::vector<TruthFrame>& truth, const std::vector<TrackFrame>& tracks,
              const ScoreParams& params) {
    Metrics m;
    m.truth_frames = static_cast<int64_t>(truth.size());
    Unwrapper ku;
    const std::map<int64_t, const TruthFrame*> truth_by_id = index_truth(truth, ku);
    m.fps = truth_fps(truth);
    std::set<int64_t> seen_frames;
    Carry carry;
    PersonFacts facts;
    if (params.breakdown) {
        facts = person_facts(truth);
        carry.facts = &facts;
        m.has_breakdown = true;
        m.breakdown = make_breakdown();
    }
    for (const auto& tf : tracks) {
        const int64_t ext = ku(tf.frame_id);
        auto it = truth_by_id.find(ext);
        if (it == truth_by_id.end()) {
            ++m.extra_frames;
        } else if (!seen_frames.insert(ext).second) {
            ++m.duplicate_frames;
        } else {
            score_frame(tf, *it->second, params, m, carry);
        }
    }
    summarise(carry, m);
    return m;
}

}  // namespace persontrack::eval
