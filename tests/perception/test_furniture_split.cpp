// A person touching low furniture chains into one object with it; the person's column is split
// off (furniture_split.cpp) so the person is classified, and tracked from the first scan.
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/perception/furniture_split.h"
#include "persontrack/perception/pipeline.h"
#include "scene_helpers.h"

using namespace persontrack::perception;

namespace {
// A person at (4, 0) with a 1.6 x 0.8 m desk, 0.75 m high, against their side.
void person_against_desk(pt_synth::Scene& s) {
    s.person(4.f, 0.f);
    s.box(3.7f, 0.3f, s.floor_z, 4.5f, 1.9f, s.floor_z + 0.75f, 700, 90);
}

const Object* largest(const pt_synth::Analysed& a) {
    const Object* best = nullptr;
    for (const auto& o : a.objects)
        if (!best || o.points > best->points) best = &o;
    return best;
}
}  // namespace

TEST_CASE("a person against a desk is split off as a person column", "[perception][split]") {
    // The desk and the person chain into one object too long for a person: no person by shape.
    pt_synth::Scene s;
    person_against_desk(s);
    const auto a = pt_synth::analyse(s);
    const Object* merged = largest(a);
    REQUIRE(merged != nullptr);
    INFO("merged w " << merged->width << " l " << merged->length << " h " << merged->height);
    REQUIRE(merged->votes.shape == -1);
    CHECK_FALSE(merged->person);
    // The column around its top holds the person; the rest is the desk.
    const PipelineParams p = preset_params("default");
    Object column, rest;
    REQUIRE(split_rising_column(a.scan, a.voxels, *merged, p.segmentation, column, rest));
    INFO("column at " << column.centroid.x() << "," << column.centroid.y() << " h " << column.height
                      << " w " << column.width << " l " << column.length);
    CHECK(std::hypot(column.centroid.x() - 4.f, column.centroid.y()) < 0.15f);
    CHECK(column.height > 1.3f);
    CHECK(shape_vote(column, p.classifier) == +1);
    CHECK(rest.max.z() < s.floor_z + 0.9f);
    CHECK(rest.width > 1.2f);
    CHECK(column.voxels.size() + rest.voxels.size() == merged->voxels.size());
}

TEST_CASE("objects without a column rising above the rest are not split", "[perception][split]") {
    // A person with arms out: the arms are no furniture, they reach up near the head.
    // A desk alone: nothing rises above its top.
    const PipelineParams p = preset_params("default");
    for (int which = 0; which < 2; ++which) {
        pt_synth::Scene s;
        if (which == 0)
            s.person(4.f, 0.f, /*arms_out=*/true);
        else
            s.box(3.7f, 0.3f, s.floor_z, 4.5f, 1.9f, s.floor_z + 0.75f, 700, 90);
        const auto a = pt_synth::analyse(s);
        const Object* o = largest(a);
        REQUIRE(o != nullptr);
        Object column, rest;
        INFO((which == 0 ? "arms out" : "desk") << " h " << o->height << " w " << o->width);
        CHECK_FALSE(split_rising_column(a.scan, a.voxels, *o, p.segmentation, column, rest));
    }
}

TEST_CASE("a person standing against a desk from the first scan is tracked from the start",
          "[perception][split][pipeline]") {
    // With the split the person is a track confirmed after the Track Threshold (3 scans);
    // without it (paper preset switch off) the merged object is no person and no track comes.
    for (bool split : {true, false}) {
        PipelineParams p = preset_params("default");
        p.segmentation.split_furniture = split;
        Pipeline pipe(p);
        int tracked_from = -1;
        FrameResult last;
        for (int f = 0; f < 12; ++f) {
            pt_synth::Scene s;
            s.office();
            person_against_desk(s);
            last = pipe.process(pt_synth::render(s, {}, uint32_t(f) * 7919u + 1u, uint16_t(f)));
            if (tracked_from < 0 && !last.tracks.empty()) tracked_from = f;
        }
        INFO("split " << split << " tracked from " << tracked_from);
        if (split) {
            CHECK(tracked_from >= 0);
            CHECK(tracked_from <= 3);
            REQUIRE(last.tracks.size() == 1);
            CHECK(std::hypot(last.tracks[0].x - 4.f, last.tracks[0].y) < 0.25f);
        } else {
            CHECK(tracked_from == -1);
        }
    }
}
