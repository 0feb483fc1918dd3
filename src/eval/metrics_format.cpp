// Metrics as JSON (for tools/evaluate-suite and tests) and as a short text report.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "persontrack/eval/metrics.h"

namespace persontrack::eval {
namespace {

double r4(double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : 0.0; }

// {"range_m": [{"bin": "0-3", "tp": .., "fn": .., "fp": .., "recall": .., "precision": ..}]}
// recall is null for a bin without visible persons, precision only on the range axis.
nlohmann::ordered_json breakdown_json(const Breakdown& b) {
    nlohmann::ordered_json j;
    for (const Axis* a : b.axes()) {
        auto rows = nlohmann::ordered_json::array();
        for (size_t i = 0; i < a->bins.size(); ++i) {
            const BinCount& c = a->bins[i];
            nlohmann::ordered_json r;
            r["bin"] = a->label(i);
            r["tp"] = c.tp;
            r["fn"] = c.fn;
            if (a->counts_fp) r["fp"] = c.fp;
            r["recall"] = c.tp + c.fn
                              ? nlohmann::ordered_json(r4(double(c.tp) / double(c.tp + c.fn)))
                              : nlohmann::ordered_json();
            if (a->counts_fp)
                r["precision"] =
                    c.tp + c.fp ? nlohmann::ordered_json(r4(double(c.tp) / double(c.tp + c.fp)))
                                : nlohmann::ordered_json();
            rows.push_back(std::move(r));
        }
        j[a->name] = std::move(rows);
    }
    return j;
}

std::string breakdown_text(const Breakdown& b) {
    std::string out;
    char buf[160];
    for (const Axis* a : b.axes()) {
        out += "by " + a->name + ":";
        for (size_t i = 0; i < a->bins.size(); ++i) {
            const BinCount& c = a->bins[i];
            if (c.tp + c.fn + c.fp == 0) continue;
            std::snprintf(buf, sizeof buf, "  %s recall %.1f%% of %lld", a->label(i).c_str(),
                          c.tp + c.fn ? 100.0 * double(c.tp) / double(c.tp + c.fn) : 100.0,
                          (long long)(c.tp + c.fn));
            out += buf;
            if (a->counts_fp) {
                std::snprintf(buf, sizeof buf, " (FP %lld)", (long long)c.fp);
                out += buf;
            }
        }
        out += "\n";
    }
    return out;
}

}  // namespace

std::string metrics_json(const Metrics& m, int indent) {
    nlohmann::ordered_json j;
    j["accuracy"] = r4(m.accuracy());
    j["table_accuracy"] = r4(m.table_accuracy());
    j["precision"] = r4(m.precision());
    j["recall"] = r4(m.recall());
    j["f1"] = r4(m.f1());
    j["mota"] = r4(m.mota());
    j["motp_m"] = r4(m.motp());
    j["id_switches"] = m.id_switches;
    j["track_losses"] = m.track_losses;
    j["mover_false_tracks"] = m.mover_false_tracks;
    j["mover_false_frames"] = m.mover_false_frames;
    j["frequency"] = r4(m.frequency());
    j["frequency_hz"] = r4(m.frequency() * m.fps);
    j["latency_median_ms"] = r4(m.latency_median_ms);
    j["latency_max_ms"] = r4(m.latency_max_ms);
    j["tp"] = m.tp;
    j["fp"] = m.fp;
    j["fn"] = m.fn;
    j["hidden_matches"] = m.hidden_matches;
    j["gt_visible"] = m.gt_visible;
    j["gt_present"] = m.gt_present;
    j["truth_frames"] = m.truth_frames;
    j["processed_frames"] = m.processed_frames;
    j["extra_frames"] = m.extra_frames;
    j["duplicate_frames"] = m.duplicate_frames;
    j["scored_track_frames"] = m.scored_track_frames;
    j["track_ids"] = m.track_ids;
    j["false_track_ids"] = m.false_track_ids;
    j["duplicates"] = m.duplicates;
    j["duplicate_track_ids"] = m.duplicate_track_ids;
    j["person_minutes"] = r4(m.person_minutes());
    j["id_switches_per_person_minute"] =
        r4(m.person_minutes() > 0 ? double(m.id_switches) / m.person_minutes() : 0.0);
    j["fps"] = r4(m.fps);
    auto persons = nlohmann::ordered_json::array();
    for (const auto& p : m.persons) {
        nlohmann::ordered_json o;
        o["id"] = p.id;
        o["present"] = p.present;
        o["visible"] = p.visible;
        o["matched"] = p.matched;
        o["recall"] = r4(p.recall());
        o["id_switches"] = p.id_switches;
        o["losses"] = p.losses;
        o["first_visible_frame"] = p.first_visible_frame;
        o["first_match_frame"] = p.first_match_frame;
        persons.push_back(std::move(o));
    }
    j["persons"] = std::move(persons);
    if (m.has_breakdown) j["breakdown"] = breakdown_json(m.breakdown);
    return j.dump(indent);
}

std::string events_jsonl(const Metrics& m) {
    std::string out;
    for (const auto& e : m.events) {
        nlohmann::ordered_json j;
        j["frame_id"] = e.frame_id;
        j["kind"] = e.kind;
        j["person"] = e.person;
        j["track"] = e.track;
        j["x"] = std::round(e.x * 1000) / 1000;
        j["y"] = std::round(e.y * 1000) / 1000;
        out += j.dump() + "\n";
    }
    return out;
}

std::string metrics_text(const Metrics& m) {
    char buf[1024];
    std::string out;
    std::snprintf(
        buf, sizeof buf,
        "frames      %lld truth, %lld processed (frequency %.2f%%, %.2f Hz)\n"
        "accuracy    %.2f%% (TP/(TP+FP+FN) %.2f%%)   precision %.2f%%   recall %.2f%%   F1 %.2f%%\n"
        "MOTA        %.4f   MOTP %.3f m   ID switches %lld   track losses %lld\n"
        "counts      TP %lld  FP %lld  FN %lld  hidden matches %lld  GT %lld visible "
        "/ %lld present\n"
        "tracks      %lld ids, %lld never on a person, %lld on a mover (%lld frames)\n"
        "latency     median %.2f ms, max %.2f ms\n",
        (long long)m.truth_frames, (long long)m.processed_frames, 100 * m.frequency(),
        m.frequency() * m.fps, 100 * m.accuracy(), 100 * m.table_accuracy(), 100 * m.precision(),
        100 * m.recall(), 100 * m.f1(), m.mota(), m.motp(), (long long)m.id_switches,
        (long long)m.track_losses, (long long)m.tp, (long long)m.fp, (long long)m.fn,
        (long long)m.hidden_matches, (long long)m.gt_visible, (long long)m.gt_present,
        (long long)m.track_ids, (long long)m.false_track_ids, (long long)m.mover_false_tracks,
        (long long)m.mover_false_frames, m.latency_median_ms, m.latency_max_ms);
    out += buf;
    for (const auto& p : m.persons) {
        std::snprintf(buf, sizeof buf,
                      "person %-4d visible %lld/%lld frames, matched %lld (recall %.2f%%), "
                      "ID switches %lld, losses %lld, first match %lld frames after first "
                      "visible\n",
                      p.id, (long long)p.visible, (long long)p.present, (long long)p.matched,
                      100 * p.recall(), (long long)p.id_switches, (long long)p.losses,
                      (long long)(p.first_match_frame < 0 || p.first_visible_frame < 0
                                      ? -1
                                      : p.first_match_frame - p.first_visible_frame));
        out += buf;
    }
    if (m.duplicates) {
        std::snprintf(buf, sizeof buf,
                      "duplicates  %lld track-frames on a person another track has (%lld ids)\n",
                      (long long)m.duplicates, (long long)m.duplicate_track_ids);
        out += buf;
    }
    if (m.has_breakdown) out += breakdown_text(m.breakdown);
    if (m.extra_frames || m.duplicate_frames) {
        std::snprintf(buf, sizeof buf,
                      "ignored     %lld frames not in the truth, %lld duplicates\n",
                      (long long)m.extra_frames, (long long)m.duplicate_frames);
        out += buf;
    }
    return out;
}

}  // namespace persontrack::eval
