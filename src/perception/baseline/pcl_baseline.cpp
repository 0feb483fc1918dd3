// The PCL pipeline a user would write: cloud copy, VoxelGrid, kd-tree Euclidean clustering.
#include "persontrack/perception/pcl_baseline.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

namespace persontrack::perception {

BaselineResult run_pcl_baseline(const ScanPoints& scan, const BaselineParams& params) {
    BaselineResult out;
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->reserve(scan.range_m.size());
    for (size_t i = 0; i < scan.range_m.size(); ++i)
        if (scan.range_m[i] > 0) cloud->push_back(pcl::PointXYZ(scan.x[i], scan.y[i], scan.z[i]));
    out.input_points = int(cloud->size());
    pcl::PointCloud<pcl::PointXYZ>::Ptr down(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    grid.setLeafSize(params.leaf_m, params.leaf_m, params.leaf_m);
    grid.filter(*down);
    out.downsampled_points = int(down->size());
    if (down->empty()) return out;
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(down);
    std::vector<pcl::PointIndices> clusters;
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(params.tolerance_m);
    ec.setMinClusterSize(params.min_cluster);
    ec.setMaxClusterSize(params.max_cluster);
    ec.setSearchMethod(tree);
    ec.setInputCloud(down);
    ec.extract(clusters);
    out.clusters = int(clusters.size());
    return out;
}

}  // namespace persontrack::perception
