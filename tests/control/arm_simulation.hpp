#pragma once
// The arm as its own model says it moves: eq_dyn, M q̈ + C q̇ + g = u + Jᵀ f_e, integrated semi-implicitly at
// the control rate. Enough to close the loop around the controller without a physics engine.

#include "sonopath/control/robot_model.hpp"
#include "sonopath/control/robot_state.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::testsupport {

class ArmSimulation {
 public:
  ArmSimulation(const control::RobotModel& model, const core::JointVector& q0);

  const control::RobotState& state() const { return state_; }
  const control::RobotTerms& terms() const { return terms_; }  // at state()
  // q̈ at the current state under torque u and the environment's wrench f_e (at the TCP, base frame).
  core::JointVector acceleration(const core::JointVector& u, const core::Vector6d& f_e) const;
  // Applies u for dt with f_e acting; the state's wrench becomes f_e (a perfect wrench estimate).
  void step(const core::JointVector& u, const core::Vector6d& f_e, double dt);

 private:
  control::RobotModelData data_;
  control::RobotState state_;
  control::RobotTerms terms_;
};

}  // namespace sonopath::testsupport
