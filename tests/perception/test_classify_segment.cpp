// Segmentation by chaining (4.3) and the three weak voters (4.4) on constructed scenes.
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/perception/object_split.h"
#include "scene_helpers.h"

using namespace persontrack::perception;

TEST_CASE("a wall segment is voted background by its normals", "[perception][classify]") {
    // A person-sized (0.6 x 1.8 m) free-standing panel fits the shape bounds, so only the normals
    // voter can reject it; it must, in the paper's sensor-axis form and the rotation-invariant one.
    for (const char* preset : {"paper", "default"}) {
        pt_synth::Scene s;
        s.box(4.f, -0.3f, s.floor_z, 4.05f, 0.3f, s.floor_z + 1.8f, 800, 120);
        const auto a = pt_synth::analyse(s, preset_params(preset));
        const Object* o = pt_synth::nearest(a, 4.f, 0.f);
        REQUIRE(o != nullptr);
        INFO(preset << " share " << o->votes.normal_share);
        CHECK(o->votes.shape == +1);
        CHECK(o->votes.normals == -1);
        CHECK_FALSE(o->person);
    }
}

TEST_CASE("a diagonal wall is background with rotation-invariant normals",
          "[perception][classify]") {
    // At 45 degrees |n_x| and |n_y| share equally, which the paper's axis test misses.
    pt_synth::Scene s;
    for (int i = 0; i < 8; ++i) {  // a staircase of thin boxes approximating a 45-degree panel
        const float t = i * 0.075f;
        s.box(3.f + t, 3.f - t - 0.075f, s.floor_z, 3.f + t + 0.075f, 3.f - t, s.floor_z + 1.8f,
              800, 120);
    }
    const auto a = pt_synth::analyse(s, preset_params("default"));
    const Object* o = pt_synth::nearest(a, 3.3f, 2.7f);
    REQUIRE(o != nullptr);
    INFO("share " << o->votes.normal_share << " rms " << o->votes.plane_rms);
    CHECK(o->votes.normals == -1);
    CHECK_FALSE(o->person);
}

TEST_CASE("a 1.7 m person-shaped cluster gets the person vote by shape", "[perception][classify]") {
    // Shape votes person; normals do not object; the object is classified person.
    for (float dist : {2.5f, 4.f, 6.f}) {
        pt_synth::Scene s;
        s.person(dist, 0.5f);
        const auto a = pt_synth::analyse(s);
        const Object* o = pt_synth::nearest(a, dist, 0.5f);
        REQUIRE(o != nullptr);
        INFO("at " << dist << " m: h " << o->height << " w " << o->width << " l " << o->length
                   << " share " << o->votes.normal_share << " rms " << o->votes.plane_rms);
        CHECK(o->height > 1.2f);
        CHECK(o->votes.shape == +1);
        CHECK(o->votes.normals == 0);
        CHECK(o->person);
        CHECK(pt_synth::objects_near(a, dist, 0.5f, 1.0f) == 1);
    }
}

TEST_CASE("shape rejects objects too wide, too tall or lying", "[perception][classify]") {
    // A 3 m long sofa-height box and a 2.6 m pillar both vote background by shape.
    pt_synth::Scene s;
    s.box(3.f, -1.5f, s.floor_z, 3.8f, 1.5f, s.floor_z + 0.9f, 500, 70);
    s.cylinder(-3.f, 0.f, 0.2f, 0.2f, s.floor_z, s.floor_z + 2.6f, 500, 70);
    const auto a = pt_synth::analyse(s);
    const Object* sofa = pt_synth::nearest(a, 3.f, 0.f, 1.f);
    const Object* pillar = pt_synth::nearest(a, -2.9f, 0.f, 0.6f);
    REQUIRE(sofa);
    REQUIRE(pillar);
    CHECK(sofa->votes.shape == -1);
    CHECK(pillar->votes.shape == -1);
    CHECK_FALSE(sofa->person);
    CHECK_FALSE(pillar->person);
}

TEST_CASE("two persons 1 m apart give two objects", "[perception][segment]") {
    // The chaining links must not bridge 1 m between shoulders (0.5 m of free space).
    pt_synth::Scene s;
    s.person(4.f, -0.5f);
    s.person(4.f, 0.5f);
    const auto a = pt_synth::analyse(s);
    const Object* left = pt_synth::nearest(a, 4.f, -0.5f, 0.3f);
    const Object* right = pt_synth::nearest(a, 4.f, 0.5f, 0.3f);
    REQUIRE(left);
    REQUIRE(right);
    CHECK(left != right);
    CHECK(left->width < 0.9f);
    CHECK(right->width < 0.9f);
    CHECK(left->person);
    CHECK(right->person);
}

TEST_CASE("two persons shoulder to shoulder chain into one object that the head split divides",
          "[perception][segment]") {
    // 0.55 m apart their arms touch, so the chaining links them (the paper preset keeps one wide
    // object); the default splits it at the dip between the two heads into two persons.
    pt_synth::Scene s;
    s.person(4.f, -0.275f);
    s.person(4.f, 0.275f);
    const auto paper = pt_synth::analyse(s, preset_params("paper"));
    CHECK(pt_synth::objects_near(paper, 4.f, 0.f, 0.8f) == 1);
    const auto a = pt_synth::analyse(s);
    CHECK(pt_synth::objects_near(a, 4.f, 0.f, 0.8f) == 2);
    const Object* left = pt_synth::nearest(a, 4.f, -0.275f, 0.2f);
    const Object* right = pt_synth::nearest(a, 4.f, 0.275f, 0.2f);
    REQUIRE(left);
    REQUIRE(right);
    CHECK(left != right);
    CHECK(left->person);
    CHECK(right->person);
}

TEST_CASE("one person with arms out gives one object", "[perception][segment]") {
    // Thin arms chain to the torso: one object about 1.8 m wide, not three; the arms are no
    // heads, so the head split leaves it whole.
    pt_synth::Scene s;
    s.person(3.f, 0.f, /*arms_out=*/true);
    const auto a = pt_synth::analyse(s);
    CHECK(pt_synth::objects_near(a, 3.f, 0.f, 1.2f, 5) == 1);
    const Object* o = pt_synth::nearest(a, 3.f, 0.f);
    REQUIRE(o);
    CHECK(o->width > 1.5f);
    CHECK(o->width < 1.9f);
}

TEST_CASE("voxels with different reflectivity do not link (eq. 4.3)", "[perception][segment]") {
    // Two panels 0.22 m apart at 6 m (within one beam gap, so geometry alone links them) but
    // with reflectivity 20 vs 200 stay separate objects.
    pt_synth::Scene s;
    s.floor = false;
    s.box(6.f, -1.11f, -0.5f, 6.05f, -0.11f, 0.5f, 500, 20);
    s.box(6.f, 0.11f, -0.5f, 6.05f, 1.11f, 0.5f, 500, 200);
    const auto a = pt_synth::analyse(s);
    const Object* l = pt_synth::nearest(a, 6.f, -0.6f, 0.4f);
    const Object* r = pt_synth::nearest(a, 6.f, 0.6f, 0.4f);
    REQUIRE(l);
    REQUIRE(r);
    CHECK(l != r);
    SegmentationParams off;
    off.use_reflectivity = false;
    std::vector<Object> objs;
    make_objects(a.scan, a.voxels, a.geom, off, objs);
    int big = 0;
    for (const auto& o : objs) big += o.points > 50;
    CHECK(big == 1);  // without eq. 4.3 they chain into one
}

TEST_CASE("a shadow object behind a moving person gets the shadow vote", "[perception][classify]") {
    // A person at 2 m, and a person-sized post fragment at 5 m straight behind them: the
    // fragment lies in the person's occlusion line and is voted background by the shadow voter.
    pt_synth::Scene s;
    s.floor = false;
    s.person(2.f, 0.f);
    s.cylinder(5.f, 0.75f, 0.1f, 0.1f, -1.2f, 0.3f, 300, 40);  // partly hidden behind
    const auto a = pt_synth::analyse(s, preset_params("default"), /*full_scan=*/false);
    const Object* person = pt_synth::nearest(a, 2.f, 0.f, 0.3f);
    const Object* behind = pt_synth::nearest(a, 5.f, 0.75f, 0.5f);
    REQUIRE(person);
    REQUIRE(behind);
    CHECK(person->votes.shadow == 0);
    CHECK(in_shadow_of(*behind, *person, ClassifierParams{}));
    CHECK(behind->votes.shadow == -1);
    CHECK_FALSE(behind->person);
    // Moved 2 m sideways it is out of the occlusion line and gets no shadow vote.
    pt_synth::Scene s2;
    s2.floor = false;
    s2.person(2.f, 0.f);
    s2.cylinder(5.f, 2.2f, 0.1f, 0.1f, -1.2f, 0.3f, 300, 40);
    const auto b = pt_synth::analyse(s2, preset_params("default"), false);
    const Object* aside = pt_synth::nearest(b, 5.f, 2.2f, 0.5f);
    REQUIRE(aside);
    CHECK(aside->votes.shadow == 0);
}

TEST_CASE("vote weights decide ties", "[perception][classify]") {
    // Shape (person) against normals (background): a tie is background; weighting shape 2x flips
    // it.
    pt_synth::Scene s;
    s.box(4.f, -0.3f, s.floor_z, 4.05f, 0.3f, s.floor_z + 1.8f, 800, 120);
    auto p = preset_params("default");
    auto a = pt_synth::analyse(s, p);
    const Object* o = pt_synth::nearest(a, 4.f, 0.f);
    REQUIRE(o);
    CHECK_FALSE(o->person);
    p.classifier.shape_weight = 2.f;
    a = pt_synth::analyse(s, p);
    o = pt_synth::nearest(a, 4.f, 0.f);
    REQUIRE(o);
    CHECK(o->person);
    CHECK(o->votes.person_score == Approx(2.f));
    CHECK(o->votes.background_score == Approx(1.f));
}

TEST_CASE("a person cut off by the field of view is found by its image rows",
          "[perception][classify]") {
    // 0.9 m from an OS1 only ~0.8 m of a person is in view. Its points' elevations, seen from the
    // sensor frame's origin 36 mm above the lidar's, stop short of the top beam's, so only the
    // rows tell that the object is cut off and may be shorter than min_height.
    Object o;
    o.points = 900;
    o.height = 0.8f;
    o.width = 0.45f;
    o.length = 0.25f;
    o.centroid = Eigen::Vector3f(0.9f, 0.f, 0.f);
    o.min = Eigen::Vector3f(0.8f, -0.2f, -0.4f);
    o.max = Eigen::Vector3f(1.0f, 0.2f, 0.4f);
    o.el_min = -0.35f;  // both inside the beams' +-0.39 rad by more than half a beam step
    o.el_max = 0.35f;
    o.row_min = 0;
    o.row_max = 31;
    ClassifierParams p;  // default: min_height 1.0, min_height_clipped 0.5
    GroundContext g;
    g.lowest_elevation = -0.39f;
    g.highest_elevation = 0.39f;
    g.rows = 32;
    CHECK(shape_vote(o, p, g) == +1);
    o.row_min = 3;  // the same object not touching the first or last row is just too short
    o.row_max = 28;
    CHECK(shape_vote(o, p, g) == -1);
}

TEST_CASE("two tracks predicted inside one object split it", "[perception][segment]") {
    // Persons crossing merge for a scan; with the head split unable to part them (dip set out of
    // reach), the two tracks' predicted centres inside the merged object divide it.
    pt_synth::Scene s;
    s.person(4.f, -0.275f);
    s.person(4.f, 0.275f);
    PipelineParams p = preset_params("default");
    p.segmentation.split_head_dip = 10.f;
    auto a = pt_synth::analyse(s, p);
    REQUIRE(pt_synth::objects_near(a, 4.f, 0.f, 0.8f) == 1);
    split_by_tracks(a.scan, a.voxels, p.segmentation, {Eigen::Vector3f(4.f, 0.f, 0.f)},
                    a.objects);  // one centre: nothing to split
    CHECK(pt_synth::objects_near(a, 4.f, 0.f, 0.8f) == 1);
    split_by_tracks(a.scan, a.voxels, p.segmentation,
                    {Eigen::Vector3f(4.f, -0.3f, 0.f), Eigen::Vector3f(4.f, 0.3f, 0.f)}, a.objects);
    CHECK(pt_synth::objects_near(a, 4.f, 0.f, 0.8f) == 2);
    const Object* left = pt_synth::nearest(a, 4.f, -0.275f, 0.2f);
    const Object* right = pt_synth::nearest(a, 4.f, 0.275f, 0.2f);
    REQUIRE(left);
    REQUIRE(right);
    CHECK(left != right);
}

namespace {
// Voxels on two perpendicular faces meeting at (4, 0): `along_x` on the face facing -y,
// `along_y` on the face facing -x, stacked in 0.3 m rows; the object holds all of them.
Object corner_object(int along_x, int along_y, VoxelSet& set) {
    set.clear();
    auto add = [&](const Eigen::Vector3f& mean, const Eigen::Vector3f& normal) {
        SuperVoxel v;
        v.centre = v.mean = mean;
        v.normal = normal;
        v.count = 10;
        set.voxels.push_back(v);
    };
    for (int i = 0; i < along_x; ++i)
        add({4.f + 0.3f * float(i / 2 + 1), 0.f, -0.9f + 0.4f * float(i % 2)}, {0, -1, 0});
    for (int i = 0; i < along_y; ++i)
        add({4.f, 0.3f * float(i / 2 + 1), -0.9f + 0.4f * float(i % 2)}, {-1, 0, 0});
    Object o;
    for (int i = 0; i < int(set.voxels.size()); ++i) o.voxels.push_back(i);
    o.width = 0.3f * float(std::max(along_x, along_y) / 2 + 1);
    return o;
}
}  // namespace

TEST_CASE("normals: a box corner votes wall, a few voxels at right angles do not",
          "[perception][classify]") {
    // Two faces at right angles are as wall-like as one face when each has a wall's worth of
    // voxels (5 + 3 here). A half-hidden person in a doorway shows its front and side in 4 + 2
    // voxels: that is no box, and the normals must not object to it.
    const ClassifierParams p = preset_params("default").classifier;
    VoxelSet set;
    float share = 0, rms = 0;
    const Object box = corner_object(5, 3, set);
    CHECK(normals_vote(box, set, p, &share, &rms) == -1);
    INFO("box share " << share << " rms " << rms);
    CHECK(rms > p.wall_plane_rms);  // not flat: only the corner rule can call it a wall
    const Object body = corner_object(4, 2, set);
    CHECK(normals_vote(body, set, p, &share, &rms) == 0);
    INFO("body share " << share << " rms " << rms);
    CHECK(share <= p.normals_share);
}
