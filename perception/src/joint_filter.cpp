#include "sonopath/perception/joint_filter.hpp"

#include <cmath>

namespace sonopath::perception {

JointFilter::JointFilter(double noise_m, double accel_mps2, double reset_s)
    : noise_m_(noise_m), accel_mps2_(accel_mps2), reset_s_(reset_s) {}

std::pair<double, double> JointFilter::gains(double dt) const {
  // Kalata 1984: the tracking index λ = σ_a·dt²/σ_m gives the optimal steady-state α, β.
  const double lambda = accel_mps2_ * dt * dt / noise_m_;
  const double r = (4.0 + lambda - std::sqrt(8.0 * lambda + lambda * lambda)) / 4.0;
  const double alpha = 1.0 - r * r;
  return {alpha, 2.0 * (2.0 - alpha) - 4.0 * std::sqrt(1.0 - alpha)};
}

Body JointFilter::update(const Body& measured, std::int64_t timestamp_usec) {
  const double dt = 1e-6 * static_cast<double>(timestamp_usec - last_usec_);
  if (!initialised_ || measured.id != body_id_ || dt <= 0.0 || dt > reset_s_) {
    for (int j = 0; j < kJointCount; ++j) {
      pos_[static_cast<std::size_t>(j)] = measured.joints_m[static_cast<std::size_t>(j)];
      vel_[static_cast<std::size_t>(j)].setZero();
    }
    initialised_ = true;
    updates_ = 1;
    body_id_ = measured.id;
    last_usec_ = timestamp_usec;
    return measured;
  }
  const auto [alpha, beta] = gains(dt);
  ++updates_;
  Body out;
  out.id = measured.id;
  for (std::size_t j = 0; j < static_cast<std::size_t>(kJointCount); ++j) {
    const Eigen::Vector3d predicted = pos_[j] + vel_[j] * dt;
    const Eigen::Vector3d residual = measured.joints_m[j] - predicted;
    pos_[j] = predicted + alpha * residual;
    vel_[j] += (beta / dt) * residual;
    out.joints_m[j] = pos_[j];
  }
  last_usec_ = timestamp_usec;
  return out;
}

}  // namespace sonopath::perception
