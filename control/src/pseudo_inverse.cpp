#include "sonopath/control/pseudo_inverse.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace sonopath::control {

PseudoInverse dampedPseudoInverse(const Jacobian& j, double threshold, double max_damping) noexcept {
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  const Matrix6d jjt = j * j.transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(jjt, Eigen::EigenvaluesOnly);
  PseudoInverse out;
  out.sigma_min = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
  double lambda2 = 0.0;
  if (out.sigma_min < threshold) {
    const double r = out.sigma_min / threshold;
    lambda2 = (1.0 - r * r) * max_damping * max_damping;
  }
  out.damped = lambda2 > 0.0;
  out.matrix = j.transpose() * (jjt + lambda2 * Matrix6d::Identity()).ldlt().solve(Matrix6d::Identity());
  return out;
}

}  // namespace sonopath::control
