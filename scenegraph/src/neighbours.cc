// Radius neighbours through PCL's kd-tree (the only PCL search use of the module).
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "internal.h"

namespace spatialcot::scenegraph::internal {

std::vector<std::vector<int>> RadiusNeighbours(const std::vector<Eigen::Vector3f>& points,
                                               double radius_m, int max_neighbours) {
  std::vector<std::vector<int>> out(points.size());
  if (points.empty()) return out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].x = points[i].x();
    (*cloud)[i].y = points[i].y();
    (*cloud)[i].z = points[i].z();
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> idx;
  std::vector<float> d2;
  for (size_t i = 0; i < points.size(); ++i) {
    tree.radiusSearch((*cloud)[i], radius_m, idx, d2, max_neighbours);
    auto& o = out[i];
    o.reserve(idx.size());
    for (int j : idx) {
      if (j != static_cast<int>(i)) o.push_back(j);
    }
  }
  return out;
}

}  // namespace spatialcot::scenegraph::internal
