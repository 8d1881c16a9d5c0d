#pragma once
// A twist, wrench or pose error: [linear; angular], 3 + 3.

#include <Eigen/Core>

namespace sonopath::core {

using Vector6d = Eigen::Matrix<double, 6, 1>;

}  // namespace sonopath::core
