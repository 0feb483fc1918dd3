// Track handler (4.5): confirmation, deletion, recover by distance, gate scaling, ids, options.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "persontrack/perception/assignment.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/tracker.h"

using namespace persontrack::perception;

namespace {

Object person_at(float x, float y, bool person = true) {
    Object o;
    o.centroid = Eigen::Vector3f(x, y, -0.3f);
    o.points = 200;
    o.width = 0.5f;
    o.length = 0.3f;
    o.height = 1.6f;
    o.person = person;
    o.votes.shape = person ? 1 : -1;
    return o;
}

std::vector<TrackOutput> confirmed(const Tracker& t) {
    std::vector<TrackOutput> out;
    t.outputs(out, nullptr);
    return out;
}

const Tracker::OcclusionQuery kNothingHidden = [](const Eigen::Vector3f&) { return false; };

// A walker at 1 m/s (0.1 m a scan) from x = 2 for `seen` scans, then `unseen` empty scans.
void walk_then_vanish(Tracker& tr, int seen, int unseen) {
    for (int i = 0; i < seen; ++i) tr.update({person_at(2.f + 0.1f * i, 0.f)}, kNothingHidden);
    for (int i = 0; i < unseen; ++i) tr.update({}, kNothingHidden);
}

}  // namespace

TEST_CASE("a track is confirmed after 3 consecutive person classifications",
          "[perception][tracker]") {
    // Scans 1 and 2 leave it tentative (reported only on request); scan 3 confirms it. With the
    // paper's last-shift prediction it is reported exactly at its centroid, at 1 m/s.
    TrackerParams p;
    p.prediction = Prediction::Shift;
    Tracker tr(p, 0.1f);
    for (int i = 0; i < 2; ++i) {
        tr.update({person_at(3.f + 0.1f * i, 0.f)}, kNothingHidden);
        CHECK(confirmed(tr).empty());
        std::vector<TrackOutput> rep, tent;
        tr.outputs(rep, &tent);
        CHECK(tent.size() == 1);
    }
    tr.update({person_at(3.2f, 0.f)}, kNothingHidden);
    const auto c = confirmed(tr);
    REQUIRE(c.size() == 1);
    CHECK(c[0].state == TrackState::Confirmed);
    CHECK(c[0].x == Approx(3.2f));
    CHECK(c[0].vx == Approx(1.0f).margin(0.01));  // 0.1 m per 0.1 s scan
}

TEST_CASE("a broken streak discards the tentative track", "[perception][tracker]") {
    // Person, nothing, person: with window = threshold = 3 the track can no longer confirm.
    Tracker tr(TrackerParams{}, 0.1f);
    tr.update({person_at(3.f, 0.f)}, kNothingHidden);
    tr.update({}, kNothingHidden);
    CHECK(tr.tracks().empty());
    // A looser window (3 of 5) tolerates the gap.
    TrackerParams loose;
    loose.confirm_window = 5;
    Tracker tl(loose, 0.1f);
    tl.update({person_at(3.f, 0.f)}, kNothingHidden);
    tl.update({}, kNothingHidden);
    tl.update({person_at(3.f, 0.f)}, kNothingHidden);
    tl.update({person_at(3.f, 0.f)}, kNothingHidden);
    CHECK(confirmed(tl).size() == 1);
}

TEST_CASE("a confirmed track is deleted after 20 missed scans", "[perception][tracker]") {
    Tracker tr(TrackerParams{}, 0.1f);
    for (int i = 0; i < 3; ++i) tr.update({person_at(3.f, 0.f)}, kNothingHidden);
    REQUIRE(confirmed(tr).size() == 1);
    for (int i = 1; i <= 19; ++i) {
        tr.update({}, kNothingHidden);
        REQUIRE(confirmed(tr).size() == 1);
        CHECK(confirmed(tr)[0].missed == i);
    }
    tr.update({}, kNothingHidden);
    CHECK(tr.tracks().empty());
}

TEST_CASE("recover by distance keeps a misclassified person tracked", "[perception][tracker]") {
    // A crouching person (not classified person, but loosely person-like) inside the 0.5 m gate
    // of the constant-velocity prediction is assigned. As written (paper) the centre stays; the
    // default moves it half way to the recovered object and resets the attempts.
    for (const char* preset : {"paper", "default"}) {
        INFO(preset);
        const bool moves = std::string(preset) == "default";
        Tracker tr(preset_params(preset).tracker, 0.1f);
        for (int i = 0; i < 3; ++i) tr.update({person_at(3.f + 0.1f * i, 0.f)}, kNothingHidden);
        Object crouch = person_at(3.3f, 0.f, false);
        crouch.height = 1.0f;
        std::vector<uint32_t> assigned;
        tr.update({crouch}, kNothingHidden, &assigned);
        REQUIRE(assigned.size() == 1);
        CHECK(assigned[0] == tr.tracks()[0].id);
        CHECK(tr.tracks()[0].missed == 0);  // not counted as a miss
        CHECK(tr.tracks()[0].centre.x() == Approx(moves ? 3.25f : 3.2f));
        // A wall-like object in the gate is not recovered and the attempt counts.
        Object wall = person_at(3.3f, 0.f, false);
        wall.votes.normals = -1;
        tr.update({wall}, kNothingHidden, &assigned);
        CHECK(assigned[0] == 0);
        CHECK(tr.tracks()[0].missed == 1);
        // Outside the gate: no recovery.
        tr.update({person_at(4.5f, 0.f, false)}, kNothingHidden, &assigned);
        CHECK(assigned[0] == 0);
        // A real person match resets the attempts.
        tr.update({person_at(3.5f, 0.f)}, kNothingHidden, &assigned);
        CHECK(assigned[0] == tr.tracks()[0].id);
        CHECK(tr.tracks()[0].missed == 0);
    }
}

TEST_CASE("the gate scales with the frame period (20 Hz halves it)", "[perception][tracker]") {
    // 0.4 m per scan is within 0.5 m at 10 Hz but beyond 0.25 m at 20 Hz (a new track instead).
    for (float period : {0.1f, 0.05f}) {
        Tracker tr(TrackerParams{}, period);
        tr.update({person_at(3.f, 0.f)}, kNothingHidden);
        tr.update({person_at(3.4f, 0.f)}, kNothingHidden);
        if (period == 0.1f) {
            REQUIRE(tr.tracks().size() == 1);
            CHECK(tr.tracks()[0].hits == 2);
        } else {
            // The first track's streak broke and it was discarded; the far object starts anew.
            REQUIRE(tr.tracks().size() == 1);
            CHECK(tr.tracks()[0].hits == 1);
            CHECK(tr.tracks()[0].id == 2);
        }
        CHECK(tr.gate_for(tr.tracks()[0]) == Approx(0.5f * period / 0.1f));
    }
}

TEST_CASE("track ids are never reused, not even after reset", "[perception][tracker]") {
    Tracker tr(TrackerParams{}, 0.1f);
    uint32_t last = 0;
    for (int round = 0; round < 3; ++round) {
        tr.update({person_at(3.f, 0.f)}, kNothingHidden);
        REQUIRE(tr.tracks().size() == 1);
        CHECK(tr.tracks()[0].id > last);
        last = tr.tracks()[0].id;
        tr.update({}, kNothingHidden);  // tentative dies
        if (round == 1) tr.reset();
    }
}

TEST_CASE("two crossing persons keep their ids", "[perception][tracker]") {
    // Persons 1 m apart walking towards each other in y, passing at 0.4 m in x.
    for (const auto& [assignment, name] : assignment_names()) {
        INFO(name);
        TrackerParams p;
        p.assignment = assignment;
        Tracker tr(p, 0.1f);
        for (int i = 0; i <= 20; ++i) {
            const float y = -1.f + 0.1f * i;
            tr.update({person_at(3.f, y), person_at(3.4f, -y)}, kNothingHidden);
        }
        const auto c = confirmed(tr);
        REQUIRE(c.size() == 2);
        const auto& a = c[0].id < c[1].id ? c[0] : c[1];
        CHECK(a.x == Approx(3.f));
        CHECK(a.y == Approx(1.f).margin(1e-4));
    }
}

TEST_CASE("Hungarian assignment beats greedy where greedy is locally wrong",
          "[perception][tracker]") {
    // Greedy takes the 0.1 pair and leaves the other row without a partner inside the gate.
    const std::vector<float> cost = {0.1f, 0.3f,  // row 0
                                     0.2f, 9.f};  // row 1 (col 1 out of gate)
    const auto g = assign_greedy(cost, 2, 2, 0.5f);
    CHECK(g[0] == 0);
    CHECK(g[1] == -1);
    const auto h = assign_hungarian(cost, 2, 2, 0.5f);
    CHECK(h[0] == 1);
    CHECK(h[1] == 0);
    // Rectangular and empty inputs.
    CHECK(assign_hungarian({0.2f, 0.1f, 0.3f}, 1, 3, 0.5f)[0] == 1);
    CHECK(assign_hungarian({}, 0, 0, 0.5f).empty());
}

TEST_CASE("prediction options follow a constant-velocity walker through misses",
          "[perception][tracker]") {
    // After 5 scans at 1 m/s and 4 missed scans, each option predicts the walker's position.
    for (const auto& [pred, name] : prediction_names()) {
        TrackerParams p;
        p.prediction = pred;
        p.gate_grows_with_missed = true;
        Tracker tr(p, 0.1f);
        walk_then_vanish(tr, 6, 4);
        const auto rois = tr.predicted_rois();
        REQUIRE(rois.size() == 1);
        INFO(name);
        CHECK(rois[0].centre.x() == Approx(3.0f).margin(0.12));
        // The walker reappears where predicted and is matched, not re-created.
        tr.update({person_at(3.0f, 0.f)}, kNothingHidden);
        REQUIRE(tr.tracks().size() == 1);
        CHECK(tr.tracks()[0].missed == 0);
    }
}

TEST_CASE("occlusion-aware coasting keeps a hidden track alive", "[perception][tracker]") {
    // Hidden behind something for 30 scans: deleted as written, kept with coast_occluded.
    const Tracker::OcclusionQuery hidden = [](const Eigen::Vector3f&) { return true; };
    for (bool coast : {false, true}) {
        TrackerParams p;
        p.coast_occluded = coast;
        Tracker tr(p, 0.1f);
        for (int i = 0; i < 3; ++i) tr.update({person_at(3.f, 0.f)}, hidden);
        for (int i = 0; i < 25; ++i) tr.update({}, hidden);
        CHECK(tr.tracks().size() == (coast ? 1u : 0u));
        if (coast) CHECK(confirmed(tr)[0].state == TrackState::Coasting);
    }
}

TEST_CASE("history keeps at most 30 past states", "[perception][tracker]") {
    Tracker tr(TrackerParams{}, 0.1f);
    for (int i = 0; i < 50; ++i) tr.update({person_at(2.f + 0.01f * i, 0.f)}, kNothingHidden);
    REQUIRE(tr.tracks().size() == 1);
    CHECK(tr.tracks()[0].history.size() == 30);
    CHECK(tr.tracks()[0].history.back().centre.x() == Approx(2.49f));
}

TEST_CASE("a track missed for more than report_missed scans is reported coasting, where predicted",
          "[perception][tracker]") {
    // A walker (0.1 m per scan) vanishes: for report_missed scans it is still "confirmed" at its
    // predicted place; after that "coasting" (kept for re-association, but not seen now). The
    // paper preset (-1) reports every live confirmed track as confirmed at its last centre.
    for (int report_missed : {2, -1}) {
        TrackerParams p;
        p.prediction = Prediction::Shift;  // exact positions: the Kalman filter smooths them
        p.report_missed = report_missed;
        p.report_predicted = report_missed >= 0;
        Tracker tr(p, 0.1f);
        for (int i = 0; i < 5; ++i) tr.update({person_at(2.f + 0.1f * i, 0.f)}, kNothingHidden);
        INFO("report_missed " << report_missed);
        for (int miss = 1; miss <= 5; ++miss) {
            tr.update({}, kNothingHidden);
            const auto out = confirmed(tr);
            REQUIRE(out.size() == 1);
            const bool seen_state = report_missed < 0 || miss <= report_missed;
            CHECK(out[0].state == (seen_state ? TrackState::Confirmed : TrackState::Coasting));
            const float expect_x = report_missed < 0 ? 2.4f : 2.4f + 0.1f * miss;
            CHECK(out[0].x == Approx(expect_x).margin(0.01));
        }
    }
}

TEST_CASE("a prediction extrapolates the velocity for at most max_extrapolate_s",
          "[perception][tracker]") {
    // A walker at 1 m/s unseen for 15 scans: the paper's prediction walks on 1.5 m; with the
    // cap at 1 s it stops 1 m on (an unseen person may have stopped as likely as walked on).
    for (float cap : {0.f, 1.f}) {
        TrackerParams p;
        p.prediction = Prediction::Shift;
        p.max_extrapolate_s = cap;
        p.coast_occluded = false;
        Tracker tr(p, 0.1f);
        walk_then_vanish(tr, 5, 14);
        const auto rois = tr.predicted_rois();  // for the 15th scan
        REQUIRE(rois.size() == 1);
        INFO("cap " << cap);
        CHECK(rois[0].centre.x() == Approx(cap > 0 ? 2.4f + 1.0f : 2.4f + 1.5f).margin(0.01));
    }
    // The Kalman prediction holds its position past the cap too (its velocity estimate after 5
    // scans is a little under 1 m/s, hence the margin).
    for (float cap : {0.f, 1.f}) {
        TrackerParams p;
        p.prediction = Prediction::Kalman;
        p.max_extrapolate_s = cap;
        p.coast_occluded = false;
        Tracker tr(p, 0.1f);
        walk_then_vanish(tr, 5, 14);
        const auto rois = tr.predicted_rois();
        REQUIRE(rois.size() == 1);
        INFO("kalman cap " << cap << " at " << rois[0].centre.x());
        if (cap > 0)
            CHECK(rois[0].centre.x() < 2.4f + 1.05f);
        else
            CHECK(rois[0].centre.x() > 2.4f + 1.1f);
    }
}

namespace {

// A person walks 2 m along x, then is gone for `absent` scans (deleted after 20), then a person
// of height `h` appears at `back` and walks on: the confirmed track's id, and the first id.
std::pair<uint32_t, uint32_t> leave_and_return(const TrackerParams& p, int absent,
                                               Eigen::Vector2f back, float h = 1.6f,
                                               bool walks = true) {
    Tracker tr(p, 0.1f);
    for (int i = 0; i <= 20; ++i)
        tr.update({person_at(walks ? 2.f + 0.1f * i : 4.f, 0.f)}, kNothingHidden);
    const uint32_t first = confirmed(tr).at(0).id;
    for (int i = 0; i < absent; ++i) tr.update({}, kNothingHidden);
    REQUIRE(confirmed(tr).empty());
    for (int i = 0; i < 5; ++i) {
        Object o = person_at(back.x() - 0.1f * i, back.y());
        o.height = h;
        tr.update({o}, kNothingHidden);
    }
    return {confirmed(tr).at(0).id, first};
}

}  // namespace

TEST_CASE("a person who leaves and comes back where they left keeps their id",
          "[perception][tracker][revive]") {
    // Gone 8 s (a doorway), back 0.4 m from where last seen: the same id, and no id is given
    // twice (the track is continued, not a new one named alike).
    const TrackerParams p;
    REQUIRE(p.revive_s >= 10.f);
    const auto [back_id, first] = leave_and_return(p, 80, {4.2f, 0.3f});
    CHECK(back_id == first);
    // The paper preset has no re-identification: a new id.
    TrackerParams paper = preset_params("paper").tracker;
    const auto [paper_back, paper_first] = leave_and_return(paper, 80, {4.2f, 0.3f});
    CHECK(paper_back > paper_first);
}

TEST_CASE("a track is not revived too late, too far, at another height, or if it never walked",
          "[perception][tracker][revive]") {
    TrackerParams p;
    p.revive_s = 5.f;
    p.revive_radius_m = 1.f;
    p.revive_height_m = 0.2f;
    // Each row changes one condition against the revived case (deleted after 20 missed scans,
    // back at once 0.4 m away at the same height). 90 scans absent: 7 s after the deletion.
    CHECK(leave_and_return(p, 20, {4.2f, 0.3f}).first ==
          leave_and_return(p, 20, {4.2f, 0.3f}).second);
    auto new_id = [](std::pair<uint32_t, uint32_t> r) { return r.first > r.second; };
    CHECK(new_id(leave_and_return(p, 90, {4.2f, 0.3f})));               // 7 s after deletion
    CHECK(new_id(leave_and_return(p, 20, {4.2f, 1.5f})));               // 1.5 m away
    CHECK(new_id(leave_and_return(p, 20, {4.2f, 0.3f}, 1.2f)));         // 0.4 m shorter
    CHECK(new_id(leave_and_return(p, 20, {4.2f, 0.3f}, 1.6f, false)));  // a surface, never moved
}

TEST_CASE("one lost track revives one new track, the nearest", "[perception][tracker][revive]") {
    // One person lost at x = 4; two persons appear, at 0.3 m and 1.2 m from there: the near one
    // continues the lost id, the other gets a fresh one.
    Tracker tr(TrackerParams{}, 0.1f);
    for (int i = 0; i <= 20; ++i) tr.update({person_at(2.f + 0.1f * i, 0.f)}, kNothingHidden);
    const uint32_t first = confirmed(tr).at(0).id;
    for (int i = 0; i < 30; ++i) tr.update({}, kNothingHidden);
    for (int i = 0; i < 4; ++i)
        tr.update({person_at(5.2f, 0.f), person_at(4.3f, 0.f)}, kNothingHidden);
    const auto c = confirmed(tr);
    REQUIRE(c.size() == 2);
    const auto& near = c[0].x < c[1].x ? c[0] : c[1];
    const auto& far = c[0].x < c[1].x ? c[1] : c[0];
    CHECK(near.id == first);
    CHECK(far.id > first);
}

TEST_CASE("a track hidden where the person vanished is continued by their new track farther on",
          "[perception][tracker][revive]") {
    // A walker is hidden for 3 s (coasting, so not deleted) and reappears 3 m further on, out of
    // the track's gate: the new track confirmed there continues the hidden one's id, which goes.
    // Each switched off, the person gets a new id: no takeover at all, or none beyond 2 m.
    const Tracker::OcclusionQuery hidden = [](const Eigen::Vector3f&) { return true; };
    struct Outcome {
        size_t tracks;  // live ones
        bool same_id;   // a confirmed track carries the walker's first id at the new place
    };
    auto run = [&](const TrackerParams& p) {
        Tracker tr(p, 0.1f);
        for (int i = 0; i <= 10; ++i) tr.update({person_at(2.f + 0.1f * i, 0.f)}, hidden);
        const uint32_t first = confirmed(tr).at(0).id;
        for (int i = 0; i < 30; ++i) tr.update({}, hidden);
        REQUIRE(tr.tracks().size() == 1);  // coasting, not deleted
        for (int i = 0; i < 3; ++i) tr.update({person_at(6.f + 0.1f * i, 0.f)}, hidden);
        bool same = false;
        for (const auto& c : confirmed(tr)) same |= c.id == first && c.x > 5.5f;
        return Outcome{tr.tracks().size(), same};
    };
    const TrackerParams p;
    REQUIRE(p.revive_stale_s <= 3.f);
    const Outcome revived = run(p);
    CHECK(revived.tracks == 1);
    CHECK(revived.same_id);
    TrackerParams off = p;
    off.revive_stale_s = 0;  // the hidden track stays beside the new one
    CHECK(run(off).tracks == 2);
    CHECK_FALSE(run(off).same_id);
    TrackerParams near_only = p;
    near_only.revive_speed_mps = 0;  // revive_radius_m (2 m) only: 3 m is too far
    CHECK(run(near_only).tracks == 2);
    CHECK_FALSE(run(near_only).same_id);
}

TEST_CASE("a track missed for a scan takes the person back where it last saw them",
          "[perception][tracker]") {
    // A walker at 1 m/s is missed for 5 scans and reappears standing where last seen: 0.5 m
    // behind the prediction, outside the 0.5 m gate the paper measures from the prediction.
    // With match_last_seen the track takes them back. Without, it misses them, and no track
    // can start on them either, since the old one sits there: the person is not tracked.
    for (bool last_seen : {true, false}) {
        TrackerParams p;
        p.prediction = Prediction::Shift;
        p.gate_grows_with_missed = false;
        p.match_last_seen = last_seen;
        Tracker tr(p, 0.1f);
        walk_then_vanish(tr, 6, 5);
        tr.update({person_at(2.55f, 0.f)}, kNothingHidden);
        INFO("match_last_seen " << last_seen);
        REQUIRE(tr.tracks().size() == 1);
        CHECK(tr.tracks()[0].missed == (last_seen ? 0 : 6));
        CHECK((tr.tracks()[0].centre.x() == Approx(2.55f)) == last_seen);
    }
}
