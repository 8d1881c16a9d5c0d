#pragma once
// The controller's reference, once per control cycle: Algorithm alg_1 with the waiting mode, the weighting
// factors, the progress time t_p, minimum-jerk recovery toward the moving trajectory, and the stiffness rule
// eq_update1/eq_update2 — table table_mode's effects per mode. Runs inside the 1 kHz cycle: after
// construction step() is noexcept, allocation-free and lock-free. Choices the paper leaves open are in
// docs/navigation.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>

#include "sonopath/core/joint_vector.hpp"
#include "sonopath/core/pose.hpp"
#include "sonopath/core/pose_reference.hpp"
#include "sonopath/core/vector6d.hpp"
#include "sonopath/navigation/mode.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/navigation/offset_blend.hpp"
#include "sonopath/navigation/path_spline.hpp"
#include "sonopath/navigation/scan_frame_track.hpp"
#include "sonopath/navigation/trajectory_update.hpp"

namespace sonopath::navigation {

// The robot's state as navigation needs it, in the base frame.
struct NavigationInput {
  double time_s = 0.0;                                                    // strictly increasing
  Eigen::Vector3d probe_position_m = Eigen::Vector3d::Zero();             // x: the probe tip
  Eigen::Quaterniond probe_orientation = Eigen::Quaterniond::Identity();  // probe → base
  core::JointVector q = core::JointVector::Zero();
  double fz_probe_N = 0.0;  // ᴱf_z: environment on probe along the probe's z, > 0 when pressing on the skin
};

enum class NavigationStatus : std::uint8_t {
  kOk,
  kNotFinite,          // an input was NaN/Inf: nothing advanced, the previous reference is repeated
  kTimeNotIncreasing,  // time_s did not advance: nothing advanced, the previous reference is repeated
};

struct NavigationOutput {
  Mode mode = Mode::kWaiting;
  core::PoseReference desired;   // x_d
  double stiffness_scale = 1.0;  // (1 − a_h)(1 − a_f): K_d = scale·K_g, K_dn = scale·K_gn
  core::JointVector q_dn = core::JointVector::Zero();
  double a_h = 0.0, a_p = 0.0, a_f = 0.0;
  double progress_s = 0.0;  // t_p
  bool progress_complete = false;
  bool trajectory_available = false;
  double path_error_m = 0.0;  // ‖x − x_d(t_p)‖ against the path point (Algorithm alg_1); 0 without one
  double tracking_error_m = 0.0;  // ‖x − x_d‖ against the reference handed to the controller
  bool update_rejected = false;   // this cycle's update was ignored: not finite, an impossible count, or a
                                  // frame not newer than the last
};

class Navigator {
 public:
  explicit Navigator(const NavigationParams& params) noexcept;

  // One control cycle. `update` is the newest perception message when it is new this cycle, else nullptr.
  // Returns the cycle's status, the one place it is reported; unless kOk, output() is the previous cycle's.
  [[nodiscard]] NavigationStatus step(const NavigationInput& in, const TrajectoryUpdate* update) noexcept;
  const NavigationOutput& output() const noexcept { return out_; }
  const NavigationParams& params() const noexcept { return p_; }

 private:
  using Samples = std::array<core::Pose, 3>;  // at t − h, t, t + h
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  double progressAt(double time_s) const noexcept;
  core::Pose pathPose(double time_s, double progress_s) const noexcept;
  core::Pose rawPose(double time_s) const noexcept;
  core::Pose outputPose(double time_s) const noexcept;
  Samples sampleOutput(double time_s) const noexcept;
  bool acceptUpdate(const TrajectoryUpdate& u) noexcept;  // true when the frame or path changed
  void smoothPath(const TrajectoryUpdate& u) noexcept;
  Mode chooseMode(const NavigationInput& in) noexcept;
  Mode debounce(Mode wanted, double time_s) noexcept;
  // `reference`: x_d at this instant (nullptr on the first cycle).
  void enterMode(Mode next, const NavigationInput& in, const core::Pose* reference) noexcept;
  // After a change of the raw reference at time_s: the offset that keeps the output equal to `before`.
  void rebaseModeOffset(double time_s, const Samples& before) noexcept;
  void rebaseUpdateOffset(double time_s, const Samples& before) noexcept;
  double nearestHandDistance(const Eigen::Vector3d& probe) const noexcept;

  NavigationParams p_;
  ScanFrameTrack track_;
  PathSpline path_;
  bool have_path_ = false;
  // The path in the scan frame, smoothed across updates: perception's poses wobble by a few degrees from
  // frame to frame, which the wrist would otherwise follow (docs/navigation.md).
  std::array<Eigen::Vector3d, TrajectoryUpdate::kMaxPoints> smooth_position_{};
  std::array<Eigen::Quaterniond, TrajectoryUpdate::kMaxPoints> smooth_orientation_{};
  int smooth_points_ = 0;
  double smooth_time_s_ = 0.0;
  std::array<Eigen::Vector3d, TrajectoryUpdate::kMaxHands> hands_{};
  int hand_count_ = 0;

  // The raw reference of the current mode, a function of time.
  Mode mode_ = Mode::kWaiting;
  double progress0_s_ = 0.0, progress_time0_s_ = 0.0, progress_rate_ = 0.0;  // t_p(τ), linear in τ
  double mode_start_s_ = 0.0;         // when the current mode was entered
  double withdraw_start_s_ = kNever;  // waiting: when the probe began to withdraw, and to park
  double park_start_s_ = kNever;
  core::Pose park_;    // the probe's pose on the first cycle
  core::Pose anchor_;  // recovery: x_i; waiting: the pose on entering; human-guided: x of this cycle
  // x_d = raw ⊕ mode offset ⊕ update offset: a mode switch fades out over mode_blend_s while perception
  // updates, arriving every 33 ms, each fade in over update_blend_s without cutting the slower fade short.
  OffsetBlend mode_offset_, update_offset_;

  std::optional<double> disagree_since_s_;  // when alg_1 first asked to swap scanning and recovery

  bool started_ = false;
  double last_time_s_ = 0.0;
  double fz_filtered_N_ = 0.0;
  std::int64_t cycles_in_mode_ = 0;
  NavigationOutput out_;
};

}  // namespace sonopath::navigation
