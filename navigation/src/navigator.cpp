#include "sonopath/navigation/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sonopath/core/so3.hpp"
#include "sonopath/navigation/minimum_jerk.hpp"

namespace sonopath::navigation {

namespace {

// h of the central differences that give ẋ_d and ẍ_d. They differentiate the reference function itself (not
// past samples), so the only error is O(h²) truncation; rounding stays near 1e-10 m/s² at h = 1 ms.
constexpr double kStep_s = 1e-3;

bool finite(const Eigen::Vector3d& v) noexcept {
  return v.allFinite();
}
bool finite(const Eigen::Quaterniond& q) noexcept {
  return q.coeffs().allFinite() && q.norm() > 1e-6;
}

bool finite(const NavigationInput& in) noexcept {
  return std::isfinite(in.time_s) && finite(in.probe_position_m) && finite(in.probe_orientation) &&
         in.q.allFinite() && std::isfinite(in.fz_probe_N);
}

bool finite(const TrajectoryUpdate& u) noexcept {
  if (!std::isfinite(u.capture_time_s)) return false;
  if (u.frame_valid && !(finite(u.frame_origin_m) && finite(u.frame_orientation))) return false;
  if (u.path_valid) {
    if (u.path_points < 1 || u.path_points > TrajectoryUpdate::kMaxPoints) return false;
    for (int i = 0; i < u.path_points; ++i)
      if (!finite(u.path_position_m[i]) || !finite(u.path_orientation[i])) return false;
  }
  if (u.hands < 0 || u.hands > TrajectoryUpdate::kMaxHands) return false;
  for (int i = 0; i < u.hands; ++i)
    if (!finite(u.hands_m[i])) return false;
  return true;
}

core::Pose withOffset(const core::Pose& pose, const core::Vector6d& e) noexcept {
  return {pose.position_m + e.head<3>(),
          (core::quaternionFromRotationVector(e.tail<3>()) * pose.orientation).normalized()};
}

// The offset (value, rate, second derivative at the middle sample) that turns `base` into `target`, fading
// over `duration_s`, or longer when the rate limits ask: long enough that fading it moves the reference at
// most max_speed_m_per_s and max_turn_rate_rad_per_s (a quintic's peak rate is 1.875 × its height over its
// duration), but the rates lengthen it to no more than max_duration_s.
struct FadeLimits {
  double max_speed_m_per_s = std::numeric_limits<double>::infinity();
  double max_turn_rate_rad_per_s = std::numeric_limits<double>::infinity();
  double max_duration_s = std::numeric_limits<double>::infinity();
};

void startOffset(OffsetBlend& offset, double time_s, const std::array<core::Pose, 3>& target,
                 const std::array<core::Pose, 3>& base, double duration_s,
                 const FadeLimits& limits) noexcept {
  std::array<core::Vector6d, 3> e;
  for (int i = 0; i < 3; ++i) {
    e[i].head<3>() = target[i].position_m - base[i].position_m;
    e[i].tail<3>() = core::orientationError(target[i].orientation, base[i].orientation);
  }
  constexpr double kPeak = 1.875;
  const double paced_s = std::max(kPeak * e[1].head<3>().norm() / limits.max_speed_m_per_s,
                                  kPeak * e[1].tail<3>().norm() / limits.max_turn_rate_rad_per_s);
  const double t = std::max(duration_s, std::min(paced_s, limits.max_duration_s));
  offset.start(time_s, e[1], (e[2] - e[0]) / (2.0 * kStep_s),
               (e[2] - 2.0 * e[1] + e[0]) / (kStep_s * kStep_s), t);
}

}  // namespace

Navigator::Navigator(const NavigationParams& params) noexcept : p_(params), track_(params.frame) {}

double Navigator::progressAt(double time_s) const noexcept {
  return std::clamp(progress0_s_ + progress_rate_ * (time_s - progress_time0_s_), 0.0, p_.task_duration_s);
}

core::Pose Navigator::pathPose(double time_s, double progress_s) const noexcept {
  const core::Pose f = track_.predict(time_s);
  const core::Pose local = path_.at(pathParameter(progress_s, p_.task_duration_s, path_.points()));
  return {f.position_m + f.orientation * local.position_m, (f.orientation * local.orientation).normalized()};
}

core::Pose Navigator::rawPose(double time_s) const noexcept {
  switch (mode_) {
    case Mode::kScanning:
      return pathPose(time_s, progressAt(time_s));
    case Mode::kRecovery: {
      // eq. position_profile toward the moving x_f(t), the path point at the current t_p; orientation by
      // SLERP.
      const core::Pose target = pathPose(time_s, progressAt(time_s));
      // Before its start the profile is continued as the polynomial, not clamped: the switch's offset is
      // fitted to samples on both sides of it, and the clamp's jerk step would leak into ẍ_d there.
      const double elapsed = time_s - mode_start_s_;
      const double phi = elapsed < 0.0 ? minimumJerkPolynomial(elapsed, p_.recovery_duration_s).phi
                                       : minimumJerkPhase(elapsed, p_.recovery_duration_s).phi;
      return {anchor_.position_m + phi * (target.position_m - anchor_.position_m),
              anchor_.orientation.slerp(phi, target.orientation).normalized()};
    }
    case Mode::kWaiting: {
      // Held, withdrawn, parked (NavigationParams::withdraw, park): each φ starts at rest, so x_d stays C²
      // without an offset.
      const double w = minimumJerkPhase(time_s - withdraw_start_s_, p_.withdraw.duration_s).phi;
      const Eigen::Vector3d beam = anchor_.orientation * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d held = anchor_.position_m - w * p_.withdraw.distance_m * beam;
      const double park = minimumJerkPhase(time_s - park_start_s_, p_.park.duration_s).phi;
      return {held + park * (park_.position_m - held),
              anchor_.orientation.slerp(park, park_.orientation).normalized()};
    }
    case Mode::kHumanGuided:
      return anchor_;
  }
  return anchor_;
}

core::Pose Navigator::outputPose(double time_s) const noexcept {
  return withOffset(withOffset(rawPose(time_s), mode_offset_.at(time_s)), update_offset_.at(time_s));
}

Navigator::Samples Navigator::sampleOutput(double time_s) const noexcept {
  return {outputPose(time_s - kStep_s), outputPose(time_s), outputPose(time_s + kStep_s)};
}

void Navigator::rebaseModeOffset(double time_s, const Samples& before) noexcept {
  Samples raw;
  for (int i = 0; i < 3; ++i) raw[i] = rawPose(time_s + (i - 1) * kStep_s);
  // Both running offsets are absorbed into the new one, which therefore fades no faster than either would
  // have: a path change being faded at the rate bounds (a 30° turn takes ≈ 2 s) must not be flung at the
  // wrist in mode_blend_s because the task ended or the mode changed meanwhile. A long jump (the probe
  // carried away by a push, then released) fades at the mode switch's rates, but within T_rec: never slower
  // than a recovery would bring the probe back.
  const double duration_s =
      std::max({p_.mode_blend_s, mode_offset_.remaining(time_s), update_offset_.remaining(time_s)});
  startOffset(
      mode_offset_, time_s, before, raw, duration_s,
      {p_.mode_blend_max_speed_m_per_s, p_.mode_blend_max_turn_rate_rad_per_s, p_.recovery_duration_s});
  update_offset_ = OffsetBlend();
}

void Navigator::rebaseUpdateOffset(double time_s, const Samples& before) noexcept {
  Samples base;
  for (int i = 0; i < 3; ++i) {
    const double t = time_s + (i - 1) * kStep_s;
    base[i] = withOffset(rawPose(t), mode_offset_.at(t));
  }
  // A large jump from perception — a path seen again after an occlusion, a jerk the tracker overshot — is
  // absorbed slowly instead of flung at the wrist.
  startOffset(update_offset_, time_s, before, base, p_.update_blend_s,
              {p_.blend_max_speed_m_per_s, p_.blend_max_turn_rate_rad_per_s});
}

bool Navigator::acceptUpdate(const TrajectoryUpdate& u) noexcept {
  if (!finite(u)) {
    out_.update_rejected = true;
    return false;
  }
  hand_count_ = u.hands;
  std::copy_n(u.hands_m.begin(), u.hands, hands_.begin());
  if (!u.frame_valid) return false;  // no skeleton: the trajectory ages as if nothing had come
  if (!track_.available(u.capture_time_s)) have_path_ = false;  // after a gap it may be another patient
  if (!track_.accept(u.capture_time_s, {u.frame_origin_m, u.frame_orientation})) {
    out_.update_rejected = true;
    return false;
  }
  // finite() has checked its point count. A pre-scan path is the patient's first; a gap (above) forgets it.
  if (u.path_valid && (p_.trajectory_source == TrajectorySource::kPerFrame || !have_path_)) {
    smoothPath(u);
    if (path_.set(smooth_position_.data(), smooth_orientation_.data(), smooth_points_)) have_path_ = true;
  }
  return true;
}

// First-order smoothing of each pose toward the newest, α = 1 − exp(−Δt/τ); a new path (none before, or
// another point count) is taken as it is.
void Navigator::smoothPath(const TrajectoryUpdate& u) noexcept {
  const int n = u.path_points;
  const bool restart = !have_path_ || n != smooth_points_ || p_.path_smoothing_s <= 0.0;
  // The step is capped at a few camera periods: a path seen again after an occlusion is approached over
  // several updates, not taken at once.
  constexpr double kMaxStep_s = 0.1;
  const double dt = std::min(u.capture_time_s - smooth_time_s_, kMaxStep_s);
  const double alpha = restart ? 1.0 : 1.0 - std::exp(-dt / p_.path_smoothing_s);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Quaterniond q = u.path_orientation[k].normalized();
    if (restart) {
      smooth_position_[k] = u.path_position_m[k];
      smooth_orientation_[k] = q;
    } else {
      smooth_position_[k] += alpha * (u.path_position_m[k] - smooth_position_[k]);
      smooth_orientation_[k] = smooth_orientation_[k].slerp(alpha, q);
    }
  }
  smooth_points_ = n;
  smooth_time_s_ = u.capture_time_s;
}

double Navigator::nearestHandDistance(const Eigen::Vector3d& probe) const noexcept {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < hand_count_; ++i) d = std::min(d, (hands_[i] - probe).norm());
  return d;
}

// Algorithm alg_1 with the waiting mode. The scanning test is read ((‖x̃‖ < ε) ∧ (a_p > a_pt)) ∨ (a_f > a_ft):
// firm contact (> 12.5 N) keeps scanning whatever the error, so a push does not interrupt the scan, and when
// the push ends with the probe displaced beyond ε the robot recovers (section "Experiment";
// docs/navigation.md).
Mode Navigator::chooseMode(const NavigationInput& in) noexcept {
  out_.path_error_m = 0.0;
  if (out_.a_h >= p_.a_ht) return Mode::kHumanGuided;
  if (!out_.trajectory_available) return Mode::kWaiting;
  out_.path_error_m = (in.probe_position_m - pathPose(in.time_s, progressAt(in.time_s)).position_m).norm();
  const bool scan = (out_.path_error_m < p_.epsilon_m && out_.a_p > p_.a_pt) || out_.a_f > p_.a_ft;
  return scan ? Mode::kScanning : Mode::kRecovery;
}

// Human-guided and waiting take over at once (safety, and nothing to track); between scanning and recovery
// the test of alg_1 must hold for switch_debounce_s, so noise at ‖x̃‖ ≈ ε or a_p ≈ a_pt does not chatter.
Mode Navigator::debounce(Mode wanted, double time_s) noexcept {
  const bool swap = (wanted == Mode::kScanning && mode_ == Mode::kRecovery) ||
                    (wanted == Mode::kRecovery && mode_ == Mode::kScanning);
  if (!swap) {
    disagree_since_s_.reset();
    return wanted;
  }
  if (!disagree_since_s_) disagree_since_s_ = time_s;
  if (time_s - *disagree_since_s_ + 1e-9 < p_.switch_debounce_s) return mode_;
  disagree_since_s_.reset();
  return wanted;
}

void Navigator::enterMode(Mode next, const NavigationInput& in, const core::Pose* reference) noexcept {
  const double t = in.time_s, tp = progressAt(t);
  // alg_1 line eq_tp: t_p advances only while scanning.
  progress0_s_ = tp;
  progress_time0_s_ = t;
  progress_rate_ = next == Mode::kScanning && tp < p_.task_duration_s ? 1.0 : 0.0;
  // x_i of a new recovery (every entry starts a fresh profile from where the probe is), the pose followed in
  // human-guided, and the pose held in waiting: table_mode fixes x_d on entering, so the reference of this
  // instant is held (the probe stays pressed as it was) — the probe's own pose only at start-up.
  anchor_ = next == Mode::kWaiting && reference
                ? *reference
                : core::Pose{in.probe_position_m, in.probe_orientation.normalized()};
  mode_start_s_ = t;
  withdraw_start_s_ = park_start_s_ = kNever;
  mode_ = next;
  cycles_in_mode_ = 0;
}

NavigationStatus Navigator::step(const NavigationInput& in, const TrajectoryUpdate* update) noexcept {
  if (!finite(in)) return NavigationStatus::kNotFinite;
  if (started_ && !(in.time_s > last_time_s_)) return NavigationStatus::kTimeNotIncreasing;
  const double t = in.time_s;
  out_.update_rejected = false;
  // ᴱf_z low-passed for a_f, as the robot's own wrench estimate is: a_f feeds back into the stiffness, and
  // through the tissue into ᴱf_z again, with a loop gain near 1 at 10 N; unfiltered, that loop rings.
  const double k_force =
      !started_ || p_.force_filter_s <= 0.0 ? 1.0 : 1.0 - std::exp(-(t - last_time_s_) / p_.force_filter_s);
  fz_filtered_N_ += k_force * (in.fz_probe_N - fz_filtered_N_);
  if (!started_) {
    started_ = true;
    enterMode(Mode::kWaiting, in, nullptr);
    park_ = anchor_;
  }
  last_time_s_ = t;
  const Samples before = sampleOutput(t);

  bool mode_changed = false, raw_changed = false;
  if (update && acceptUpdate(*update)) raw_changed = mode_ == Mode::kScanning || mode_ == Mode::kRecovery;
  if (!track_.available(t)) have_path_ = false;
  out_.trajectory_available = have_path_;

  out_.a_h = handFactor(nearestHandDistance(in.probe_position_m), p_.weights);
  out_.a_f = forceFactor(fz_filtered_N_, p_.weights);
  out_.a_p = 0.0;
  if (track_.available(t)) {
    const core::Pose f = track_.predict(t);
    out_.a_p = positionFactor(f.orientation.conjugate() * (in.probe_position_m - f.position_m), p_.weights);
  }

  const Mode next = debounce(chooseMode(in), t);
  if (next != mode_) {
    enterMode(next, in, &before[1]);
    mode_changed = true;
  } else if (mode_ == Mode::kHumanGuided) {
    anchor_ = {in.probe_position_m, in.probe_orientation.normalized()};  // x_d = x, at rest
  }
  if (mode_ == Mode::kWaiting) {
    const double waited_s = t - mode_start_s_;
    if (withdraw_start_s_ == kNever && waited_s >= p_.withdraw.after_s &&
        fz_filtered_N_ > p_.withdraw.min_force_N)
      withdraw_start_s_ = t;
    if (park_start_s_ == kNever && waited_s >= p_.park.after_s) park_start_s_ = t;
  }
  // The task is done: hold the last pose, smoothly. Decided two steps early, so that the three samples the
  // re-fit keeps continuous (t ± 1 ms) all lie before t_p's clamp at T: samples across it read a kink in
  // ẋ_d as an acceleration (ω_d rose from 0.02 to 0.56 rad/s on a path that turns 0.5 rad along its length).
  if (mode_ == Mode::kScanning && progress_rate_ > 0.0 &&
      progressAt(t + 2.0 * kStep_s) >= p_.task_duration_s) {
    progress0_s_ = p_.task_duration_s;
    progress_time0_s_ = t;
    progress_rate_ = 0.0;
    mode_changed = true;
  }
  if (mode_changed)
    rebaseModeOffset(t, before);
  else if (raw_changed)
    rebaseUpdateOffset(t, before);

  // table_mode: q_dn follows q every cycle when guided, every N cycles in recovery, and is held from the
  // moment of entry in waiting and scanning.
  if (cycles_in_mode_ == 0 || mode_ == Mode::kHumanGuided ||
      (mode_ == Mode::kRecovery && cycles_in_mode_ % p_.recovery_qdn_period_cycles == 0))
    out_.q_dn = in.q;
  ++cycles_in_mode_;

  const Samples now = sampleOutput(t);
  core::PoseReference& d = out_.desired;
  d.position_m = now[1].position_m;
  d.orientation = now[1].orientation;
  d.velocity.head<3>() = (now[2].position_m - now[0].position_m) / (2.0 * kStep_s);
  d.acceleration.head<3>() =
      (now[2].position_m - 2.0 * now[1].position_m + now[0].position_m) / (kStep_s * kStep_s);
  const Eigen::Vector3d w_before = core::orientationError(now[1].orientation, now[0].orientation) / kStep_s;
  const Eigen::Vector3d w_after = core::orientationError(now[2].orientation, now[1].orientation) / kStep_s;
  d.velocity.tail<3>() = 0.5 * (w_before + w_after);
  d.acceleration.tail<3>() = (w_after - w_before) / kStep_s;

  out_.mode = mode_;
  out_.stiffness_scale = (1.0 - out_.a_h) * (1.0 - out_.a_f);  // eq_update1, eq_update2
  out_.progress_s = progressAt(t);
  out_.progress_complete = out_.progress_s >= p_.task_duration_s;
  out_.tracking_error_m = (in.probe_position_m - d.position_m).norm();
  return NavigationStatus::kOk;
}

}  // namespace sonopath::navigation
