#include "sonopath/perception/scan_frame_estimator.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace sonopath::perception {

namespace {

// Component of v perpendicular to the unit axis, normalised; nullopt if (nearly) parallel.
std::optional<Eigen::Vector3d> perpendicular(const Eigen::Vector3d& v, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d p = v - v.dot(axis) * axis;
  const double n = p.norm();
  if (!(n > 1e-6)) return std::nullopt;
  return p / n;
}

}  // namespace

std::optional<core::ScanFrame> scanFrameFromJoints(const Body& b, ArterySide side, double artery_angle) {
  const Eigen::Vector3d neck = b.joint(JointId::kNeck);
  const Eigen::Vector3d spine = b.joint(JointId::kHead) - neck;
  if (!(spine.norm() > 1e-3)) return std::nullopt;
  const Eigen::Vector3d x = spine.normalized();

  const Eigen::Vector3d ear_mid = 0.5 * (b.joint(JointId::kEarLeft) + b.joint(JointId::kEarRight));
  const Eigen::Vector3d face_mid =
      (b.joint(JointId::kNose) + 0.5 * (b.joint(JointId::kEyeLeft) + b.joint(JointId::kEyeRight))) / 2.0;
  // Facing from face-minus-ears, and from the ear line: with x up and left = +y, facing = x × (right − left).
  const auto f_face = perpendicular(face_mid - ear_mid, x);
  const auto f_ears = perpendicular(x.cross(b.joint(JointId::kEarRight) - b.joint(JointId::kEarLeft)), x);
  if (!f_face && !f_ears) return std::nullopt;
  const Eigen::Vector3d f_sum =
      (f_face ? *f_face : Eigen::Vector3d::Zero()) + (f_ears ? *f_ears : Eigen::Vector3d::Zero());
  const auto f = perpendicular(f_sum, x);
  if (!f) return std::nullopt;

  core::ScanFrame frame;
  frame.origin_m = neck;
  if (const auto t =
          perpendicular(x.cross(b.joint(JointId::kClavicleRight) - b.joint(JointId::kClavicleLeft)), x))
    frame.head_angle_rad = std::atan2(t->cross(*f).dot(x), t->dot(*f));
  // f × x points to the patient's right (x up, f forward).
  const double s = side == ArterySide::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d y = std::cos(artery_angle) * *f + s * std::sin(artery_angle) * f->cross(x);
  frame.rotation.col(0) = x;
  frame.rotation.col(1) = y.normalized();
  frame.rotation.col(2) = x.cross(frame.rotation.col(1));
  return frame;
}

ScanFrameEstimator::ScanFrameEstimator(const PerceptionConfig& c, ArterySide side)
    : axis_filter_(c.joint_noise_m, c.axis_accel_mps2, c.filter_reset_s),
      face_filter_(c.joint_noise_m, c.face_accel_mps2, c.filter_reset_s),
      side_(side),
      artery_angle_rad_(c.artery_angle_rad),
      settle_frames_(c.filter_settle_frames) {
  if (c.segment_shape_time_constant_s > 0.0) {
    torso_.emplace(std::vector{JointId::kNeck, JointId::kSpineChest, JointId::kClavicleLeft,
                               JointId::kClavicleRight, JointId::kShoulderLeft, JointId::kShoulderRight},
                   c.segment_shape_time_constant_s, c.torso_rotation_time_constant_s, c.filter_reset_s);
    // The head turns quickly: its rotation is taken as fitted.
    head_.emplace(std::vector{JointId::kHead, JointId::kNose, JointId::kEyeLeft, JointId::kEyeRight,
                              JointId::kEarLeft, JointId::kEarRight},
                  c.segment_shape_time_constant_s, 0.0, c.filter_reset_s);
  }
}

std::optional<core::ScanFrame> ScanFrameEstimator::update(const Body& patient, std::int64_t timestamp_usec) {
  Body fitted = patient;
  for (auto* s : {&torso_, &head_})
    if (*s) (*s)->apply(fitted, timestamp_usec);
  Body filtered = axis_filter_.update(fitted, timestamp_usec);
  const Body face = face_filter_.update(fitted, timestamp_usec);
  for (auto j :
       {JointId::kNose, JointId::kEyeLeft, JointId::kEyeRight, JointId::kEarLeft, JointId::kEarRight})
    filtered.joint(j) = face.joint(j);
  return scanFrameFromJoints(filtered, side_, artery_angle_rad_);
}

}  // namespace sonopath::perception
