#pragma once
// Three draws of a distribution as a vector, in a fixed order. Eigen::Vector3d(d(rng), d(rng), d(rng)) leaves
// the order of the draws to the compiler (gcc draws z first, clang x), so the same seed would give other
// recordings, sensor noise and test data under each. The order here is gcc's, z then y then x: everything
// generated before this helper existed (the bundled sample among it) stays bit-identical.

#include <Eigen/Core>

namespace sonopath::core {

template <typename Distribution, typename Rng>
Eigen::Vector3d randomVector3(Distribution& d, Rng& rng) {
  const double z = d(rng);
  const double y = d(rng);
  const double x = d(rng);
  return {x, y, z};
}

}  // namespace sonopath::core
