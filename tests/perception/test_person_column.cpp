// What stays out of the background model around a person (4.2.1): no voxel left in the model may
// reach, with its 2r neighbourhood of Alg. 2, any point of a person standing in the first scan.
#include <catch2/catch.hpp>

#include "persontrack/perception/person_column.h"
#include "scene_helpers.h"

using namespace persontrack::perception;

TEST_CASE("no voxel outside a person's column reaches the person's points within rho",
          "[perception][background]") {
    // A person standing on the floor of an office, seen in full as on the first scan: the floor
    // under and around its feet is voxelized too, and some of it would cover the lower legs.
    pt_synth::Scene s;
    s.office();
    s.person(4.f, 0.5f);
    const auto p = preset_params("default");
    const auto a = pt_synth::analyse(s, p);
    std::vector<int> persons;
    for (size_t i = 0; i < a.objects.size(); ++i)
        if (a.objects[i].person) persons.push_back(int(i));
    REQUIRE(persons.size() == 1);
    const Object& person = a.objects[size_t(persons[0])];
    const float rho = p.background.radius_factor * p.voxel.radius;

    std::vector<char> keep_out;
    keep_out_person_columns(a.voxels, a.objects, persons, rho, keep_out);
    REQUIRE(keep_out.size() == a.voxels.voxels.size());

    int reaching_ground = 0;  // ground voxels within rho of a person point: must all be out
    int kept_out = 0, left_in = 0;
    for (size_t i = 0; i < a.voxels.voxels.size(); ++i) {
        const SuperVoxel& v = a.voxels.voxels[i];
        kept_out += keep_out[i] != 0;
        bool reaches = false;
        for (int vi : person.voxels) {
            const SuperVoxel& pv = a.voxels.voxels[size_t(vi)];
            for (int k = 0; k < pv.count && !reaches; ++k) {
                const int px = a.voxels.members[size_t(pv.first + k)];
                const Eigen::Vector3f q(a.scan.x[px], a.scan.y[px], a.scan.z[px]);
                reaches = (q - v.centre).norm() <= rho;
            }
        }
        if (reaches && v.ground) ++reaching_ground;
        if (reaches && !keep_out[i]) ++left_in;
    }
    CHECK(reaching_ground > 0);  // the floor does reach the legs: the case is a real one
    CHECK(left_in == 0);
    // The rest of the office stays in the model: only the person and the floor around it go.
    CHECK(kept_out < int(a.voxels.voxels.size()) / 10);
    for (int v : person.voxels) CHECK(keep_out[size_t(v)]);
}
