// Shared steps for perception tests: voxelize + segment + classify one synthetic scan in full.
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <vector>

#include "persontrack/perception/classifier.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"
#include "synth_scene.h"

namespace pt_synth {

struct Analysed {
    persontrack::perception::ScanPoints scan;
    persontrack::perception::ScanGeometry geom;
    persontrack::perception::VoxelSet voxels;
    std::vector<persontrack::perception::Object> objects;
};

// Full-scan voxelization (ground removed), segmentation and classification, as on a first scan.
inline Analysed analyse(const Scene& scene,
                        const persontrack::perception::PipelineParams& p =
                            persontrack::perception::preset_params("default"),
                        bool full_scan = true) {
    using namespace persontrack::perception;
    Analysed a;
    a.scan = render(scene);
    a.geom = make_scan_geometry(a.scan);
    VoxelScratch scratch;
    voxelize(a.scan, a.geom, p.voxel, nullptr, scratch, a.voxels);
    mark_ground(a.voxels, scene.floor ? scene.floor_z : estimate_floor_z(a.voxels, p.voxel),
                p.voxel);
    for (auto& v : a.voxels.voxels) v.sparse = v.count < p.voxel.min_points;
    make_objects(a.scan, a.voxels, a.geom, p.segmentation, a.objects);
    classify(a.objects, a.voxels, p.classifier, full_scan);
    return a;
}

// The object whose centroid is nearest (x, y) on the ground plane, or null beyond `within`.
inline const persontrack::perception::Object* nearest(const Analysed& a, float x, float y,
                                                      float within = 0.6f) {
    const persontrack::perception::Object* best = nullptr;
    float bd = within;
    for (const auto& o : a.objects) {
        const float d = std::hypot(o.centroid.x() - x, o.centroid.y() - y);
        if (d < bd && o.points >= 10) {
            bd = d;
            best = &o;
        }
    }
    return best;
}

inline int objects_near(const Analysed& a, float x, float y, float within, int min_points = 10) {
    int n = 0;
    for (const auto& o : a.objects)
        if (o.points >= min_points && std::hypot(o.centroid.x() - x, o.centroid.y() - y) < within)
            ++n;
    return n;
}

// Pixels of valid returns within `radius` of pixel `seed`, by testing every pixel (sorted): what a
// kd-tree radius search would return, to hold the image-window search against.
inline std::vector<int> brute_force_neighbours(const persontrack::perception::ScanPoints& scan,
                                               int seed, float radius) {
    std::vector<int> out;
    const size_t s = size_t(seed);
    for (size_t p = 0; p < scan.range_m.size(); ++p) {
        if (scan.range_m[p] <= 0) continue;
        const float dx = scan.x[p] - scan.x[s], dy = scan.y[p] - scan.y[s],
                    dz = scan.z[p] - scan.z[s];
        if (dx * dx + dy * dy + dz * dz <= radius * radius) out.push_back(int(p));
    }
    return out;
}

// REQUIREs window_neighbours == brute force on every `stride`-th pixel with a return beyond
// 0.3 m; returns how many seeds were compared.
inline int window_search_matches_brute_force(const persontrack::perception::ScanPoints& scan,
                                             size_t stride, float radius) {
    using namespace persontrack::perception;
    const ScanGeometry geom = make_scan_geometry(scan);
    std::vector<int> fast;
    int compared = 0;
    for (size_t seed = 0; seed < scan.range_m.size(); seed += stride) {
        if (scan.range_m[seed] < 0.3f) continue;
        window_neighbours(scan, geom, int(seed), radius, fast);
        std::sort(fast.begin(), fast.end());
        INFO("seed " << seed << " range " << scan.range_m[seed]);
        REQUIRE(fast == brute_force_neighbours(scan, int(seed), radius));
        ++compared;
    }
    return compared;
}

}  // namespace pt_synth
