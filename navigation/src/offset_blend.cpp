#include "sonopath/navigation/offset_blend.hpp"

namespace sonopath::navigation {

void OffsetBlend::start(double start_s, const core::Vector6d& e, const core::Vector6d& de,
                        const core::Vector6d& dde, double duration_s) noexcept {
  // The quintic with e, ė, ë given at 0 and all three zero at T.
  const double t = duration_s, t2 = t * t, t3 = t2 * t;
  start_s_ = start_s;
  duration_s_ = duration_s;
  c_[0] = e;
  c_[1] = de;
  c_[2] = 0.5 * dde;
  c_[3] = -(20.0 * e + 12.0 * t * de + 3.0 * t2 * dde) / (2.0 * t3);
  c_[4] = (30.0 * e + 16.0 * t * de + 3.0 * t2 * dde) / (2.0 * t3 * t);
  c_[5] = -(12.0 * e + 6.0 * t * de + t2 * dde) / (2.0 * t3 * t2);
}

core::Vector6d OffsetBlend::at(double time_s) const noexcept {
  const double s = time_s - start_s_;
  if (!(s < duration_s_)) return core::Vector6d::Zero();
  core::Vector6d y = c_[5];
  for (int k = 4; k >= 0; --k) y = y * s + c_[k];  // Horner
  return y;
}

}  // namespace sonopath::navigation
