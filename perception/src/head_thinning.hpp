#pragma once
// What HeadTracker and PCL's ICP reference (instrumentation/include/sonopath/instrumentation/head_icp.hpp)
// share: how the head's points are thinned and the radius their normals come from.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "sonopath/perception/recording.hpp"

namespace sonopath::perception::detail {

// Normals from the head's points within this radius: noisy normals bias point-to-plane ICP toward no motion
// (errors in the regressors), most about the axis a round head turns on, so they come from every point of
// the crop, not the thinned reference.
inline constexpr double kHeadNormalRadius_m = 0.015;

// Every ⌈n / max⌉-th finite point of the cloud, into `out` (within its capacity).
void thin(const Cloud& cloud, std::size_t max_points, std::vector<Eigen::Vector3d>& out);

}  // namespace sonopath::perception::detail
