// Shared steps for perception tests: voxelize + segment + classify one synthetic scan in full.
#pragma once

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

}  // namespace pt_synth
