#include "sonopath/sim/tissue_model.hpp"

#include <algorithm>

namespace sonopath::sim {

TissueContact tissueContact(const NeckSurface& neck, const Eigen::Vector3d& tip, const Eigen::Vector3d& v,
                            const system::TissueParams& p) {
  TissueContact c;
  if (!neck.withinHeight(tip)) return c;
  const Eigen::Vector3d l = neck.pose.inverse() * tip;
  const double a = neck.semi_ap_m, b = neck.semi_lateral_m;
  if ((l.x() / a) * (l.x() / a) + (l.y() / b) * (l.y() / b) >= 1.0) return c;  // outside the skin
  Eigen::Vector3d inward;
  c.indentation_m = neck.distance(tip, &inward);
  c.touching = true;
  c.skin_normal = -inward;
  const double v_n = v.dot(c.skin_normal);  // < 0 while pressing in
  const double f_n = std::max(0.0, tissueNormalForce(c.indentation_m, p) - p.damping_Ns_per_m * v_n);
  const Eigen::Vector3d v_t = v - v_n * c.skin_normal;
  Eigen::Vector3d f_t = -p.tangential_damping_Ns_per_m * v_t;
  const double cap = p.friction_coefficient * f_n;
  if (f_t.norm() > cap) f_t *= cap / f_t.norm();
  c.force_on_probe_N = f_n * c.skin_normal + f_t;
  return c;
}

}  // namespace sonopath::sim
