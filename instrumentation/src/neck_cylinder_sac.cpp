#include "sonopath/instrumentation/neck_cylinder_sac.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <memory>

#include "neck_cylinder_checks.hpp"  // perception's own, so that both fits are checked alike

namespace sonopath::instrumentation {

using namespace perception;
using perception::detail::addModelUncertainty;
using perception::detail::checked;
using perception::detail::inRange;
using perception::detail::onAxis;

std::optional<NeckCylinder> fitNeckCylinderSac(const Cloud& neck, const core::ScanFrame& guess,
                                               const PerceptionConfig& config, CylinderMiss* miss) {
  const auto fail = [&](CylinderMiss m) -> std::optional<NeckCylinder> {
    if (miss) *miss = m;
    return std::nullopt;
  };
  auto points = std::make_shared<Cloud>();
  for (const auto& p : neck)
    if (inRange(p, guess, config)) points->push_back(p);
  if (static_cast<int>(points->size()) < config.cylinder_min_points) return fail(CylinderMiss::kTooFewPoints);

  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimate;
  estimate.setInputCloud(points);
  estimate.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimate.setKSearch(config.normal_neighbours);
  estimate.compute(*normals);

  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_CYLINDER);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setNormalDistanceWeight(0.1);
  sac.setMaxIterations(2000);
  sac.setDistanceThreshold(0.004);
  sac.setRadiusLimits(config.cylinder_radius_min_m, config.cylinder_radius_max_m);
  sac.setInputCloud(points);
  sac.setInputNormals(normals);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  sac.segment(inliers, coefficients);
  if (coefficients.values.size() != 7 ||
      static_cast<int>(inliers.indices.size()) < config.cylinder_min_points)
    return fail(CylinderMiss::kNoConvergence);

  const auto& v = coefficients.values;
  NeckCylinder c;
  c.axis = Eigen::Vector3d(v[3], v[4], v[5]).normalized();
  if (c.axis.dot(guess.rotation.col(0)) < 0) c.axis = -c.axis;
  c.point_m = onAxis(Eigen::Vector3d(v[0], v[1], v[2]), c.axis, guess.origin_m);
  c.radius_m = v[6];
  c.points = static_cast<int>(inliers.indices.size());
  double sum2 = 0;
  for (const int i : inliers.indices) {
    const Eigen::Vector3d p = (*points)[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    const double d = (p - onAxis(c.point_m, c.axis, p)).norm() - c.radius_m;
    sum2 += d * d;
  }
  c.rms_m = std::sqrt(sum2 / c.points);
  // RANSAC gives no covariance of its own.
  addModelUncertainty(c, config);
  return checked(c, guess, config, miss);
}

}  // namespace sonopath::instrumentation
