#include "arm_simulation.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace sonopath::testsupport {

ArmSimulation::ArmSimulation(const control::RobotModel& model, const core::JointVector& q0) : data_(model) {
  state_.q = q0;
  if (!data_.compute(state_.q, state_.dq, terms_))
    throw std::runtime_error("ArmSimulation: KDL failed at q0");
}

core::JointVector ArmSimulation::acceleration(const core::JointVector& u, const core::Vector6d& f_e) const {
  return terms_.mass.ldlt().solve(u + terms_.jacobian.transpose() * f_e - terms_.coriolis - terms_.gravity);
}

void ArmSimulation::step(const core::JointVector& u, const core::Vector6d& f_e, double dt) {
  state_.dq += acceleration(u, f_e) * dt;
  state_.q += state_.dq * dt;
  state_.time_s += dt;
  state_.wrench_ext_base = f_e;
  if (!data_.compute(state_.q, state_.dq, terms_)) throw std::runtime_error("ArmSimulation: KDL failed");
}

}  // namespace sonopath::testsupport
