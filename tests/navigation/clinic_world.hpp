#pragma once
// A kinematic stand-in for the clinic, enough to drive Navigator with the signals of the paper's experiment:
// a neck (cylinder of radius 55 mm about the scan frame's x-axis) that may turn, a straight trajectory 3 cm
// under its skin on the artery side, a robot that tracks x_d critically damped at 15 rad/s (like the
// impedance controller) and cannot sink more than 10 mm into the tissue (1 N/mm, so ≈ 10 N in contact), a
// camera at 30 Hz with 50 ms latency, and scripted people.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <vector>

#include "sonopath/navigation/navigator.hpp"

namespace sonopath::testsupport {

struct ClinicScript {
  double duration_s = 10.0;
  std::function<bool(double)> camera_on = [](double) { return true; };
  std::function<double(double)> head_angle_rad = [](double) { return 0.0; };
  std::function<Eigen::Vector3d(double)> neck_shift_m = [](double) { return Eigen::Vector3d::Zero(); };
  // While set, the doctor's hand holds the probe and has carried it this far from where it took it (base
  // frame).
  std::function<std::optional<Eigen::Vector3d>(double)> hand_carries_probe_by = [](double) {
    return std::optional<Eigen::Vector3d>();
  };
  // A hand in view that does not hold the probe (base frame).
  std::function<std::optional<Eigen::Vector3d>(double)> free_hand_at = [](double) {
    return std::optional<Eigen::Vector3d>();
  };
  // While > 0, the patient pushes the probe away from the neck at this speed (m/s) with 20 N.
  std::function<double(double)> push_speed_m_per_s = [](double) { return 0.0; };
};

struct CycleRecord {
  double t = 0;
  navigation::NavigationInput in;
  int update = -1;  // index into ClinicWorld::deliveries() of the update seen this cycle, or −1
  navigation::NavigationOutput out;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  double fz_N = 0;
};

class ClinicWorld {
 public:
  static constexpr double kDt = 1e-3;
  static constexpr double kNeckRadius = 0.055, kDepth = 0.03, kMaxIndent = 0.010, kTissue_N_per_m = 1000.0;
  static constexpr int kPoints = 100;
  static constexpr double kPathStart = 0.01,
                          kPathLength = 0.06;  // along the scan frame's x (perception default)

  explicit ClinicWorld(navigation::NavigationParams params = {});

  // The true scan frame in base at time t, and the trajectory's point u ∈ [0, N − 1] on it.
  static core::Pose neckFrame(const ClinicScript& s, double t);
  static Eigen::Vector3d pathPoint(const ClinicScript& s, double t, double u);
  // Where the probe starts: 35 cm from the neck on the artery side.
  static Eigen::Vector3d homePosition();

  std::vector<CycleRecord> run(const ClinicScript& script);
  // Every perception update the navigator was handed, in order.
  const std::vector<navigation::TrajectoryUpdate>& deliveries() const { return deliveries_; }

 private:
  void publish(double capture_t, const ClinicScript& s, const Eigen::Vector3d& probe);

  navigation::NavigationParams params_;
  navigation::Navigator nav_;
  std::vector<std::pair<double, navigation::TrajectoryUpdate>> in_flight_;
  std::vector<navigation::TrajectoryUpdate> deliveries_;
};

// Run-length of the modes: the sequence of distinct modes in order.
std::vector<navigation::Mode> modeSequence(const std::vector<CycleRecord>& records);
// Jumps of x_d and ẋ_d (linear part): the largest per-cycle change not explained by the reference's own
// derivative (trapezoidal rule), so a fast but smooth reference scores ≈ 0 and a step scores its height.
struct Continuity {
  double max_jump_m = 0, max_velocity_jump_m_per_s = 0, max_speed_m_per_s = 0, max_accel_m_per_s2 = 0;
  double max_jump_t = 0, max_velocity_jump_t = 0;  // where the largest jumps are
};
Continuity continuity(const std::vector<CycleRecord>& records, navigation::Mode skip_within);

}  // namespace sonopath::testsupport
