#include "sonopath/instrumentation/head_icp.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/registration/icp.h>

#include <cmath>
#include <memory>
#include <vector>

#include "head_thinning.hpp"  // perception's own, so that both registrations see the same points

namespace sonopath::instrumentation {

using namespace perception;
using perception::detail::kHeadNormalRadius_m;
using perception::detail::thin;

std::optional<HeadRegistration> registerHeadIcp(const Cloud& moving, const Cloud& fixed,
                                                const PerceptionConfig& c, const HeadRegistration& guess) {
  using PointN = pcl::PointNormal;
  const auto withNormals = [&](const Cloud& cloud, int max_points) {
    std::vector<Eigen::Vector3d> thinned;
    thinned.reserve(static_cast<std::size_t>(max_points));
    thin(cloud, static_cast<std::size_t>(max_points), thinned);
    auto xyz = std::make_shared<Cloud>();
    for (const auto& p : thinned) xyz->emplace_back(p.x(), p.y(), p.z());
    // As HeadTracker's: each thinned point's normal from all the cloud's points within the radius.
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(xyz);
    ne.setSearchSurface(std::make_shared<Cloud>(cloud));
    ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
    ne.setRadiusSearch(kHeadNormalRadius_m);
    ne.setViewPoint(0, 0, 0);
    pcl::PointCloud<pcl::Normal> normals;
    ne.compute(normals);
    auto out = std::make_shared<pcl::PointCloud<PointN>>();
    for (std::size_t i = 0; i < xyz->size(); ++i) {
      if (!std::isfinite(normals[i].normal_x)) continue;
      PointN p;
      p.getVector3fMap() = (*xyz)[i].getVector3fMap();
      p.getNormalVector3fMap() = normals[i].getNormalVector3fMap();
      out->push_back(p);
    }
    return out;
  };
  const auto source = withNormals(moving, c.head_moving_points);
  const auto target = withNormals(fixed, c.head_reference_points);
  if (static_cast<int>(source->size()) < c.head_min_points ||
      static_cast<int>(target->size()) < c.head_min_points)
    return std::nullopt;
  pcl::IterativeClosestPointWithNormals<PointN, PointN> icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(c.head_correspondence_m);
  icp.setMaximumIterations(10 * c.head_iterations);
  icp.setTransformationEpsilon(1e-12);
  icp.setEuclideanFitnessEpsilon(1e-12);
  Eigen::Matrix4f start = Eigen::Matrix4f::Identity();
  start.topLeftCorner<3, 3>() = guess.rotation.cast<float>();
  start.topRightCorner<3, 1>() = guess.translation_m.cast<float>();
  pcl::PointCloud<PointN> aligned;
  icp.align(aligned, start);
  if (!icp.hasConverged()) return std::nullopt;
  const Eigen::Matrix4d t = icp.getFinalTransformation().cast<double>();
  HeadRegistration r;
  r.rotation = t.topLeftCorner<3, 3>();
  r.translation_m = t.topRightCorner<3, 1>();
  // The same statistics as HeadTracker's, from PCL's nearest neighbours.
  pcl::KdTreeFLANN<PointN> tree;
  tree.setInputCloud(target);
  std::vector<int> index(1);
  std::vector<float> d2(1);
  double sum2 = 0;
  for (const auto& p : *source) {
    PointN q = p;
    q.getVector3fMap() = (r.rotation * p.getVector3fMap().cast<double>() + r.translation_m).cast<float>();
    if (tree.nearestKSearch(q, 1, index, d2) < 1 || d2[0] > c.head_correspondence_m * c.head_correspondence_m)
      continue;
    const PointN& m = (*target)[static_cast<std::size_t>(index[0])];
    const double e =
        m.getNormalVector3fMap().cast<double>().dot((q.getVector3fMap() - m.getVector3fMap()).cast<double>());
    sum2 += e * e;
    ++r.matched;
  }
  if (r.matched == 0) return std::nullopt;
  r.rms_m = std::sqrt(sum2 / r.matched);
  return r;
}

}  // namespace sonopath::instrumentation
