// The column of a person (ground-plane box, floor to top) and the floor within rho of it.
#include "persontrack/perception/person_column.h"

#include <algorithm>

namespace persontrack::perception {

void keep_out_person_columns(const VoxelSet& set, const std::vector<Object>& objects,
                             const std::vector<int>& persons, float rho,
                             std::vector<char>& keep_out) {
    keep_out.resize(set.voxels.size(), 0);
    for (int k : persons) {
        const Object& o = objects[size_t(k)];
        for (int v : o.voxels) keep_out[size_t(v)] = 1;
        for (size_t i = 0; i < set.voxels.size(); ++i) {
            if (keep_out[i]) continue;
            const SuperVoxel& v = set.voxels[i];
            const Eigen::Vector3f& c = v.centre;
            const float dx = std::max({0.f, o.min.x() - c.x(), c.x() - o.max.x()});
            const float dy = std::max({0.f, o.min.y() - c.y(), c.y() - o.max.y()});
            const float grow = v.ground ? rho : 0.f;  // the floor reaches up rho into the legs
            keep_out[i] = dx * dx + dy * dy <= grow * grow && c.z() <= o.max.z() + grow;
        }
    }
}

}  // namespace persontrack::perception
