// Debug detail of one scan: point labels, the voxels of objects, the objects with their votes.
#include "persontrack/perception/debug_frame.h"

namespace persontrack::perception {

namespace {

void label_points(const VoxelSet& voxels, const SuperVoxel& v, PointLabel label, DebugFrame& d) {
    for (int k = 0; k < v.count; ++k)
        d.point_labels[size_t(voxels.members[size_t(v.first + k)])] = label;
}

// The debug records keep plain x/y/z fields (the JSON's), filled from Eigen vectors.
template <typename V, typename T>
void put(const V& v, T& x, T& y, T& z) {
    x = v.x();
    y = v.y();
    z = v.z();
}

DebugVoxel debug_voxel(const SuperVoxel& v, int object) {
    DebugVoxel dv;
    put(v.centre, dv.x, dv.y, dv.z);
    put(v.dims(), dv.sx, dv.sy, dv.sz);
    put(v.normal, dv.nx, dv.ny, dv.nz);
    dv.points = v.count;
    dv.object = object;
    return dv;
}

DebugObject debug_object(const Object& o, int track_id) {
    DebugObject dob;
    put(o.centroid, dob.x, dob.y, dob.z);
    dob.width = o.width;
    dob.length = o.length;
    dob.height = o.height;
    put(o.min, dob.min_x, dob.min_y, dob.min_z);
    put(o.max, dob.max_x, dob.max_y, dob.max_z);
    dob.points = o.points;
    dob.votes = o.votes;
    dob.person = o.person;
    dob.track_id = track_id;
    return dob;
}

}  // namespace

void fill_debug(const ScanPoints& scan, const std::vector<uint8_t>& moving, const VoxelSet& voxels,
                const std::vector<Object>& objects, const std::vector<uint32_t>& object_track,
                DebugFrame& d) {
    d.w = scan.w;
    d.h = scan.h;
    const size_t n = size_t(scan.w) * scan.h;
    d.point_labels.assign(n, PointLabel::None);
    const bool full = moving.size() != n;  // creation scan: every point was voxelized
    for (size_t p = 0; p < n; ++p)
        if (scan.range_m[p] > 0)
            d.point_labels[p] = (!full && moving[p]) ? PointLabel::Moving : PointLabel::Background;
    d.voxels.clear();
    d.objects.clear();
    std::vector<int> voxel_object(voxels.voxels.size(), -1);
    for (size_t i = 0; i < objects.size(); ++i)
        for (int v : objects[i].voxels) voxel_object[size_t(v)] = int(i);
    for (size_t i = 0; i < voxels.voxels.size(); ++i) {
        const SuperVoxel& v = voxels.voxels[i];
        if (v.ground) label_points(voxels, v, PointLabel::Ground, d);
        if (voxel_object[i] >= 0) d.voxels.push_back(debug_voxel(v, voxel_object[i]));
    }
    for (size_t i = 0; i < objects.size(); ++i) {
        const Object& o = objects[i];
        d.objects.push_back(debug_object(o, i < object_track.size() ? int(object_track[i]) : 0));
        if (!o.person) continue;
        for (int v : o.voxels)
            label_points(voxels, voxels.voxels[size_t(v)], PointLabel::Person, d);
    }
    // Debug voxels were appended in voxel order; list each object's own.
    for (size_t i = 0; i < d.voxels.size(); ++i)
        d.objects[size_t(d.voxels[i].object)].voxels.push_back(int(i));
}

}  // namespace persontrack::perception
