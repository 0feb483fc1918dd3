// Per-frame Hungarian matching of tracks to truth persons and the counts behind every metric.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "persontrack/eval/metrics.h"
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
double Metrics::motp() const { return ratio(distance_sum, double(tp), 0.0); }
double Metrics::frequency() const {
    return ratio(double(processed_frames), double(truth_frames), 0.0);
}

Metrics score(const std::vector<TruthFrame>& truth, const std::vector<TrackFrame>& tracks,
              const ScoreParams& params) {
    Metrics m;
    m.truth_frames = static_cast<int64_t>(truth.size());

    // Index the truth by extended frame id; the tracks are unwrapped from the same reference.
    std::map<int64_t, const TruthFrame*> truth_by_id;
    Unwrapper tu;
    for (const auto& f : truth) truth_by_id.emplace(tu(f.frame_id), &f);
    Unwrapper ku;
    if (!truth.empty()) ku(truth.front().frame_id);

    // Frame rate from the truth's sensor times, for the thesis's Hz figure.
    if (truth.size() >= 2 && truth.back().sensor_time_ns > truth.front().sensor_time_ns) {
        const double span_s = (truth.back().sensor_time_ns - truth.front().sensor_time_ns) * 1e-9;
        m.fps = double(truth.size() - 1) / span_s;
    }

    std::set<int64_t> seen_frames;
    std::vector<double> latencies;
    std::map<int, PersonScore> persons;           // by truth id
    std::unordered_map<int, int64_t> last_track;  // person -> track id at its last match
    std::unordered_map<int64_t, int> prev_pair;   // track id -> person id, previous scored frame
    std::set<int> prev_visible_matched;           // persons matched while visible, previous frame
    std::set<int64_t> all_tracks, person_tracks, mover_tracks;
    int64_t scored_index = 0;

    for (const auto& tf : tracks) {
        const int64_t ext = ku(tf.frame_id);
        auto it = truth_by_id.find(ext);
        if (it == truth_by_id.end()) {
            ++m.extra_frames;
            continue;
        }
        if (!seen_frames.insert(ext).second) {
            ++m.duplicate_frames;
            continue;
        }
        const TruthFrame& gt = *it->second;
        ++m.processed_frames;
        auto note = [&](const char* kind, int person, int64_t track, double x, double y) {
            if (params.record_events) m.events.push_back({gt.frame_id, kind, person, track, x, y});
        };
        latencies.push_back(tf.latency_ms);

        std::vector<const TrackObject*> trk;
        for (const auto& t : tf.tracks)
            if (scored_state(t.state, params)) trk.push_back(&t);
        m.scored_track_frames += static_cast<int64_t>(trk.size());
        for (const auto* t : trk) all_tracks.insert(t->id);

        const auto& ppl = gt.persons;
        std::vector<char> vis(ppl.size());
        for (size_t j = 0; j < ppl.size(); ++j) {
            vis[j] = ppl[j].visible && ppl[j].points >= params.min_points;
            PersonScore& ps = persons[ppl[j].id];
            ps.id = ppl[j].id;
            ++ps.present;
            ++m.gt_present;
            if (vis[j]) {
                ++ps.visible;
                ++m.gt_visible;
                if (ps.first_visible_frame < 0) ps.first_visible_frame = scored_index;
            }
        }

        // Tracks are rows, persons columns.
        const int R = static_cast<int>(trk.size()), C = static_cast<int>(ppl.size());
        const Tiers tier(std::min(R, C), params.gate_m);
        std::vector<float> cost(size_t(R) * C);
        for (int r = 0; r < R; ++r) {
            for (int c = 0; c < C; ++c) {
                const double d = bev(trk[r]->x, trk[r]->y, ppl[c].x, ppl[c].y);
                float k = float(d);
                if (!vis[c]) k += tier.hidden;
                auto pp = prev_pair.find(trk[r]->id);
                if (pp == prev_pair.end() || pp->second != ppl[c].id) k += tier.new_pair;
                cost[size_t(r) * C + c] = d > params.gate_m ? 2 * tier.gate : k;
            }
        }
        // The perception layer's Hungarian solver: one implementation for tracker and scorer.
        const std::vector<int> assign = perception::assign_hungarian(cost, R, C, tier.gate);

        std::vector<int> track_of_person(C, -1);
        std::unordered_map<int64_t, int> pairs;
        std::set<int> visible_matched;
        for (int r = 0; r < R; ++r) {
            const int c = assign[r];
            if (c < 0) continue;
            const double d = bev(trk[r]->x, trk[r]->y, ppl[c].x, ppl[c].y);
            if (d > params.gate_m) continue;  // float rounding at the gate edge
            track_of_person[c] = r;
            pairs[trk[r]->id] = ppl[c].id;
            person_tracks.insert(trk[r]->id);
            PersonScore& ps = persons[ppl[c].id];
            auto last = last_track.find(ppl[c].id);
            if (last != last_track.end() && last->second != trk[r]->id) {
                ++ps.id_switches;
                ++m.id_switches;
                note("IDSW", ppl[c].id, trk[r]->id, ppl[c].x, ppl[c].y);
            }
            last_track[ppl[c].id] = trk[r]->id;
            if (vis[c]) {
                ++m.tp;
                ++ps.matched;
                m.distance_sum += d;
                visible_matched.insert(ppl[c].id);
                if (ps.first_match_frame < 0) ps.first_match_frame = scored_index;
            } else {
                ++m.hidden_matches;
            }
        }
        for (int c = 0; c < C; ++c) {
            if (!vis[c] || track_of_person[c] >= 0) continue;
            ++m.fn;
            note("FN", ppl[c].id, 0, ppl[c].x, ppl[c].y);
            if (prev_visible_matched.count(ppl[c].id)) {
                ++m.track_losses;
                ++persons[ppl[c].id].losses;
                note("LOSS", ppl[c].id, 0, ppl[c].x, ppl[c].y);
            }
        }
        for (int r = 0; r < R; ++r) {
            if (pairs.count(trk[r]->id)) continue;
            ++m.fp;
            note("FP", 0, trk[r]->id, trk[r]->x, trk[r]->y);
            for (const auto& mv : gt.movers) {
                if (bev(trk[r]->x, trk[r]->y, mv.x, mv.y) <= params.gate_m) {
                    ++m.mover_false_frames;
                    mover_tracks.insert(trk[r]->id);
                    break;
                }
            }
        }
        prev_pair = std::move(pairs);
        prev_visible_matched = std::move(visible_matched);
        ++scored_index;
    }

    m.track_ids = static_cast<int64_t>(all_tracks.size());
    m.mover_false_tracks = static_cast<int64_t>(mover_tracks.size());
    for (int64_t id : all_tracks)
        if (!person_tracks.count(id)) ++m.false_track_ids;
    for (auto& [id, ps] : persons) m.persons.push_back(ps);
    if (!latencies.empty()) {
        std::sort(latencies.begin(), latencies.end());
        const size_t n = latencies.size();
        m.latency_median_ms =
            n % 2 ? latencies[n / 2] : 0.5 * (latencies[n / 2 - 1] + latencies[n / 2]);
        m.latency_max_ms = latencies.back();
    }
    return m;
}

}  // namespace persontrack::eval
