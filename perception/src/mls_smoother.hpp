#pragma once
// Moving least squares smoothing of the neck cloud (paper: Alexa et al. 2003), with PCL's
// pcl::MovingLeastSquares: local polynomial fit, points projected onto it, normals from the fit. This is the
// reference implementation; faster paths are tested against it.

#include <pcl/point_types.h>

#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

struct MlsResult {
  NormalCloud::Ptr cloud;       // smoothed points with (unoriented) unit normals
  double residual_rms_m = 0.0;  // RMS distance the projection moved the points: how well the surface fits
};

class MlsSmoother {
 public:
  MlsSmoother(double search_radius_m, int polynomial_order);
  MlsResult smooth(const Cloud& input) const;

 private:
  double radius_m_;
  int order_;
};

}  // namespace sonopath::perception
