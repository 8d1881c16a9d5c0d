#include "clinic_world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonopath::testsupport {

using navigation::Mode;

namespace {

constexpr double kTrackingOmega = 15.0, kCameraPeriod_s = 1.0 / 30.0, kLatency_s = 0.05, kPushForce_N = 20.0;

Eigen::Matrix3d baseFromScan() {
  Eigen::Matrix3d r;  // scan x up (base z), scan y toward the robot (base −x), z = x × y
  r.col(0) = Eigen::Vector3d(0, 0, 1);
  r.col(1) = Eigen::Vector3d(-1, 0, 0);
  r.col(2) = r.col(0).cross(r.col(1));
  return r;
}

Eigen::Quaterniond probeInScan() {
  Eigen::Matrix3d r;  // z along the inward normal (−y), x along the neck, y = z × x
  r.col(0) = Eigen::Vector3d(1, 0, 0);
  r.col(2) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = r.col(2).cross(r.col(0));
  return Eigen::Quaterniond(r);
}

const Eigen::Vector3d kNeckBase(0.55, 0.0, 0.35);

}  // namespace

ClinicWorld::ClinicWorld(navigation::NavigationParams params) : params_(params), nav_(params) {}

core::Pose ClinicWorld::neckFrame(const ClinicScript& s, double t) {
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(s.head_angle_rad(t), Eigen::Vector3d::UnitX()));
  return {kNeckBase + s.neck_shift_m(t), Eigen::Quaterniond(baseFromScan()) * turn};
}

Eigen::Vector3d ClinicWorld::homePosition() {
  return kNeckBase + baseFromScan() * Eigen::Vector3d(0.04, 0.35, 0.0);
}

Eigen::Vector3d ClinicWorld::pathPoint(const ClinicScript& s, double t, double u) {
  const core::Pose f = neckFrame(s, t);
  return f.position_m + f.orientation * Eigen::Vector3d(kPathStart + kPathLength * u / (kPoints - 1),
                                                        kNeckRadius - kDepth, 0.0);
}

void ClinicWorld::publish(double capture_t, const ClinicScript& s, const Eigen::Vector3d& probe) {
  navigation::TrajectoryUpdate u;
  const core::Pose f = neckFrame(s, capture_t);
  u.capture_time_s = capture_t;
  u.frame_valid = true;
  u.frame_origin_m = f.position_m;
  u.frame_orientation = f.orientation;
  u.path_valid = true;
  u.path_points = kPoints;
  for (int i = 0; i < kPoints; ++i) {
    u.path_position_m[i] =
        Eigen::Vector3d(kPathStart + kPathLength * i / (kPoints - 1), kNeckRadius - kDepth, 0.0);
    u.path_orientation[i] = probeInScan();
  }
  u.hands = 0;
  if (s.hand_carries_probe_by(capture_t)) u.hands_m[u.hands++] = probe + Eigen::Vector3d(0, 0, 0.03);
  if (const auto h = s.free_hand_at(capture_t)) u.hands_m[u.hands++] = *h;
  in_flight_.emplace_back(capture_t + kLatency_s, u);
}

std::vector<CycleRecord> ClinicWorld::run(const ClinicScript& s) {
  std::vector<CycleRecord> records;
  Eigen::Vector3d x = homePosition(), v = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond(baseFromScan()) * probeInScan() *
                         Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  bool grabbed = false;
  Eigen::Vector3d grabbed_at = Eigen::Vector3d::Zero();
  double next_capture = 0.0;
  const int cycles = static_cast<int>(std::lround(s.duration_s / kDt));
  records.reserve(static_cast<std::size_t>(cycles));
  for (int k = 1; k <= cycles; ++k) {
    const double t = k * kDt;
    if (t >= next_capture) {
      if (s.camera_on(t)) publish(t, s, x);
      next_capture += kCameraPeriod_s;
    }
    // Like the latest-value buffer: only the newest message that has arrived is seen.
    int update = -1;
    auto arrived =
        std::find_if(in_flight_.rbegin(), in_flight_.rend(), [&](const auto& m) { return m.first <= t; });
    if (arrived != in_flight_.rend()) {
      update = static_cast<int>(deliveries_.size());
      deliveries_.push_back(arrived->second);
      in_flight_.erase(in_flight_.begin(), arrived.base());
    }

    // The robot: held by the doctor, pushed by the patient, or tracking x_d; the tissue stops it 10 mm deep.
    const auto& prev = nav_.output();
    const double push = s.push_speed_m_per_s(t);
    const core::Pose neck = neckFrame(s, t);
    Eigen::Vector3d local = neck.orientation.conjugate() * (x - neck.position_m);
    const Eigen::Vector3d outward = neck.orientation * Eigen::Vector3d(0, local.y(), local.z()).normalized();
    const auto carried = s.hand_carries_probe_by(t);
    if (carried) {
      if (!grabbed) grabbed_at = x;
      x = grabbed_at + *carried;
    } else if (push > 0.0) {
      x += push * kDt * outward;
    } else if (k > 1) {  // critically damped tracking of x_d, like the impedance controller at K_g
      const Eigen::Vector3d a = kTrackingOmega * kTrackingOmega * (prev.desired.position_m - x) +
                                2.0 * kTrackingOmega * (prev.desired.velocity.head<3>() - v);
      v += a * kDt;
      x += v * kDt;
      q = q.slerp(kDt * kTrackingOmega, prev.desired.orientation).normalized();
    }
    if (carried || push > 0.0) v.setZero();
    grabbed = carried.has_value();
    local = neck.orientation.conjugate() * (x - neck.position_m);
    const double radial = std::hypot(local.y(), local.z());
    double depth = local.x() > -0.05 && local.x() < 0.15 ? kNeckRadius - radial : -1.0;
    if (depth > kMaxIndent) {  // the tissue stops the probe: no motion further in
      x += (depth - kMaxIndent) * outward;
      v -= std::min(0.0, v.dot(outward)) * outward;
      depth = kMaxIndent;
    }
    const double fz = push > 0.0 ? kPushForce_N : kTissue_N_per_m * std::max(depth, 0.0);

    navigation::NavigationInput in;
    in.time_s = t;
    in.probe_position_m = x;
    in.probe_orientation = q;
    for (int j = 0; j < core::kJoints; ++j) in.q[j] = 0.2 * std::sin(0.7 * t + j);
    in.fz_probe_N = fz;
    if (nav_.step(in, update < 0 ? nullptr : &deliveries_[static_cast<std::size_t>(update)]) !=
        navigation::NavigationStatus::kOk)
      throw std::logic_error("ClinicWorld: navigation refused its input at t = " + std::to_string(t));
    const auto& out = nav_.output();
    records.push_back({t, in, update, out, x, fz});
  }
  return records;
}

std::vector<Mode> modeSequence(const std::vector<CycleRecord>& records) {
  std::vector<Mode> seq;
  for (const auto& r : records)
    if (seq.empty() || seq.back() != r.out.mode) seq.push_back(r.out.mode);
  return seq;
}

Continuity continuity(const std::vector<CycleRecord>& records, Mode skip_within) {
  Continuity c;
  for (std::size_t k = 1; k < records.size(); ++k) {
    if (records[k - 1].out.mode == skip_within && records[k].out.mode == skip_within) continue;
    const auto &a = records[k - 1].out.desired, &b = records[k].out.desired;
    const double dt = records[k].t - records[k - 1].t;
    const double jump = (b.position_m - a.position_m - 0.5 * dt * (a.velocity + b.velocity).head<3>()).norm();
    const double velocity_jump =
        (b.velocity - a.velocity - 0.5 * dt * (a.acceleration + b.acceleration)).head<3>().norm();
    if (jump > c.max_jump_m) c.max_jump_m = jump, c.max_jump_t = records[k].t;
    if (velocity_jump > c.max_velocity_jump_m_per_s)
      c.max_velocity_jump_m_per_s = velocity_jump, c.max_velocity_jump_t = records[k].t;
    c.max_speed_m_per_s = std::max(c.max_speed_m_per_s, b.velocity.head<3>().norm());
    c.max_accel_m_per_s2 = std::max(c.max_accel_m_per_s2, b.acceleration.head<3>().norm());
  }
  return c;
}

}  // namespace sonopath::testsupport
