#pragma once
// Scripted people for the closed loop (`sonopath simulate`): what the patient and the doctor do, and when.
// The patient breathes and sways throughout, and may arrive late, turn the head, tilt forward, sneeze (a
// short jerk), dodge (lean away from the probe), move the body, and push the probe with a hand. The doctor's
// hand may approach the probe, grab it (a grip spring that drags it), carry it, let go and withdraw.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/core/interval.hpp"
#include "sonopath/sim/people_pose.hpp"
#include "sonopath/sim/scan_world.hpp"

namespace sonopath::sim {

struct HeadTurn {
  core::Interval when;
  double yaw_rad = 0;  // + toward the patient's left (away from a probe on the right)
};
struct Tilt {
  core::Interval when;
  double forward_rad = 0;
};
// A forward jerk of kDuration_s: neck 6°, trunk 1.5° (the neck's side moves ≈ 2 cm and back).
struct Sneeze {
  static constexpr double kDuration_s = 0.4;
  double at_s = 0;
  double end_s() const { return at_s + kDuration_s; }
};
struct Dodge {
  core::Interval when;
  Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();  // the whole patient: away in 0.25 s, back in 1.5 s
};
struct BodyMove {
  core::Interval when;  // moves over the interval and stays
  Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();
};
struct Push {
  core::Interval when;
  double peak_N = 0;  // the patient's hand pushes the probe back along its beam, a smooth bump, if the
                      // probe is at the neck when it begins (ClosedLoopScript)
};
struct Grab {
  double approach_s = 0, grab_s = 0, release_s = 0, gone_s = 0;  // hand reaches in, holds, lets go, is gone
  Eigen::Vector3d carry_m = Eigen::Vector3d::Zero();             // how far the hand carries the probe (world)
};

struct ClosedLoopScenario {
  std::string name;
  std::string description;
  double duration_s = 0;
  double patient_arrives_s = 0;  // absent (not yet seated) before
  double sway_m = 0.008;         // the restless patient's sideways sway; 0: none
  double sway_period_s = 7.0;
  bool breathes = true;  // the chest's 3 mm / 2 mm breathing (4 s period) moves the neck
  std::vector<HeadTurn> head_turns;
  std::vector<Tilt> tilts;
  std::vector<Sneeze> sneezes;
  std::vector<Dodge> dodges;
  std::vector<BodyMove> moves;
  std::vector<Push> pushes;
  std::vector<Grab> grabs;
  std::vector<double> snapshot_times_s;  // when `sonopath simulate` takes its pictures
};

// carotid_restless (the paper's experiment), approach_only, phantom, head_turn, doctor_grab, grab_release,
// contact_loss.
// Throws UsageError otherwise.
ClosedLoopScenario closedLoopScenarioByName(const std::string& name);
std::vector<std::string> closedLoopScenarioNames();

// Plays a scenario against the world: the people's pose and the disturbance on the probe at time t. Stateful
// (the doctor takes the probe where it is), so call it once per step in order.
class ClosedLoopScript {
 public:
  explicit ClosedLoopScript(ClosedLoopScenario scenario);
  void at(double t_s, const ScanWorld& world, PeoplePose& people, ProbeDisturbance& disturbance);

 private:
  // A patient pushes a probe that touches them: a push whose start finds the probe farther from the skin than
  // this (held away by the doctor, say) does nothing; one that starts on the skin follows the probe.
  static constexpr double kPushReach_m = 0.02;
  static bool probeWithinPatientsReach(const ScanWorld& world);

  ClosedLoopScenario s_;
  bool grabbed_ = false;
  int grab_index_ = -1;
  Eigen::Vector3d grip_at_grab_ = Eigen::Vector3d::Zero();                // where the hand took the probe
  Eigen::Quaterniond attitude_at_grab_ = Eigen::Quaterniond::Identity();  // and the TCP's attitude then
  Eigen::Vector3d hand_at_release_ = Eigen::Vector3d::Zero();             // where it let go
  Eigen::Vector3d approach_from_ = Eigen::Vector3d::Zero();
  std::vector<std::optional<bool>> push_reaches_;  // per push, decided when it begins
};

}  // namespace sonopath::sim
