#include "mls_smoother.hpp"

#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <cmath>

namespace sonopath::perception {

MlsSmoother::MlsSmoother(double search_radius_m, int polynomial_order)
    : radius_m_(search_radius_m), order_(polynomial_order) {}

MlsResult MlsSmoother::smooth(const Cloud& input) const {
  MlsResult result;
  result.cloud = std::make_shared<NormalCloud>();
  if (input.empty()) return result;
  auto in = std::make_shared<Cloud>(input);
  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointNormal> mls;
  mls.setInputCloud(in);
  mls.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  mls.setSearchRadius(radius_m_);
  mls.setPolynomialOrder(order_);
  mls.setComputeNormals(true);
  mls.setUpsamplingMethod(pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointNormal>::NONE);
  mls.process(*result.cloud);

  // Points with too few neighbours are dropped, so pair outputs with inputs through the corresponding
  // indices.
  const auto idx = mls.getCorrespondingIndices();
  double sum = 0.0;
  std::size_t n = 0;
  if (idx && idx->indices.size() == result.cloud->size()) {
    for (std::size_t i = 0; i < result.cloud->size(); ++i) {
      const auto& a = result.cloud->points[i];
      const auto& b = input.points[static_cast<std::size_t>(idx->indices[i])];
      sum += (a.getVector3fMap() - b.getVector3fMap()).squaredNorm();
      ++n;
    }
  }
  result.residual_rms_m = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  return result;
}

}  // namespace sonopath::perception
