#pragma once
// The neck's response to the probe tip. Soft tissue stiffens with load (docs/sources.md, Neck: ≈ 0.3 N/mm at
// small indentation); with x_d 3 cm under the skin the controller and the tissue are springs in series, and
// the paper's ≈ 10 N needs the tissue near 1 N/mm at that load (docs/sources.md, "Contact force at
// equilibrium"). So, normal to the skin:
//   f_n = k0 δ + ½ k1 δ² + c δ̇   (δ ≥ 0: indentation; never pulling),
// with k0 = 300 N/m and k1 = 1.4e5 N/m²: 0.3 N/mm at first touch, 10 N at 10 mm (secant 1 N/mm, tangent
// 1.7 N/mm). Tangentially, gel-lubricated skin: viscous friction capped at μ f_n. Computed analytically on
// the true neck surface (the elliptic cylinder the camera sees) and applied to the probe as an external
// force.

#include <Eigen/Core>

#include "sonopath/sim/clinic_scene.hpp"
#include "sonopath/system/simulation_params.hpp"

namespace sonopath::sim {

struct TissueContact {
  bool touching = false;
  double indentation_m = 0.0;
  Eigen::Vector3d force_on_probe_N = Eigen::Vector3d::Zero();  // world frame, at the tip
  Eigen::Vector3d skin_normal = Eigen::Vector3d::Zero();       // outward, world
};

// tip_velocity: of the probe tip relative to the skin (world). Only the neck's side surface is in contact;
// the head and the torso are not.
TissueContact tissueContact(const NeckSurface& neck, const Eigen::Vector3d& tip_world,
                            const Eigen::Vector3d& tip_velocity, const system::TissueParams& p);

// f_n(δ) of the static law, for tests and documentation.
inline double tissueNormalForce(double indentation_m, const system::TissueParams& p) {
  return indentation_m <= 0.0
             ? 0.0
             : p.k0_N_per_m * indentation_m + 0.5 * p.k1_N_per_m2 * indentation_m * indentation_m;
}

}  // namespace sonopath::sim
