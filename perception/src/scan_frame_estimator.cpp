#include "scan_frame_estimator.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "motion_filter.hpp"
#include "sonopath/core/angles.hpp"
#include "sonopath/core/so3.hpp"

namespace sonopath::perception {

namespace {

using core::skew;
using detail::MotionFilter;
// The origin with one more state: the depth offset of the cylinder's axis from the true one (see correct()).
using OriginFilter = detail::BasicMotionFilter<1>;
// The face with three more: where it faced in the head tracker's reference (see predict()).
using FaceFilter = detail::BasicMotionFilter<3>;

// Variance of a starting value no measurement has spoken for yet: the first measurement alone decides.
constexpr double kVagueVariance = 1.0;
// Starting rate uncertainty: a neck may be swaying, a head already turning.
constexpr double kOriginRateSigmaMps = 0.1, kAxialRateSigmaMps = 0.01, kTurnRateSigmaRadps = 0.5,
                 kFaceRateSigmaRadps = 2.0;
// The radius that turns a sideways shift of the origin into an azimuth until a cylinder has been fitted:
// a slim neck's, so that the azimuth's uncertainty is not understated.
constexpr double kDefaultRadiusM = 0.05;
// Added to the head measurement's variance in every direction: its own is singular along the face.
constexpr double kHeadFloorVariance = 1e-8;

// Component of v perpendicular to the unit axis, normalised; nullopt if (nearly) parallel.
std::optional<Eigen::Vector3d> perpendicular(const Eigen::Vector3d& v, const Eigen::Vector3d& axis,
                                             double* length = nullptr) {
  const Eigen::Vector3d p = v - v.dot(axis) * axis;
  const double n = p.norm();
  if (length) *length = n;
  if (!(n > 1e-6)) return std::nullopt;
  return p / n;
}

Eigen::Matrix3d isotropic(double sigma) {
  return sigma * sigma * Eigen::Matrix3d::Identity();
}

// Across the unit axis at one density, along it at another.
Eigen::Matrix3d split(const Eigen::Vector3d& axis, double across, double along) {
  const Eigen::Matrix3d a = axis * axis.transpose();
  return across * (Eigen::Matrix3d::Identity() - a) + along * a;
}

}  // namespace

std::optional<SkeletonFrame> skeletonFrame(const Body& b, double noise, double neck_factor,
                                           double head_factor) {
  SkeletonFrame s;
  s.neck_m = b.joint(JointId::kNeck);
  s.neck_sigma_m = noise * neck_factor;
  const Eigen::Vector3d spine = b.joint(JointId::kHead) - s.neck_m;
  const double length = spine.norm();
  if (!(length > 1e-3)) return std::nullopt;
  s.axis = spine / length;
  s.axis_sigma_rad = noise * std::hypot(neck_factor, head_factor) / length;

  // Facing from face-minus-ears (the face's mean holds NOSE and the eyes' mean: variance 3/8 σ², the ears'
  // mean 1/2 σ²) and from the ear line (x up, left = +y: facing = x × (right − left)), each ⊥ x, combined by
  // their variances.
  const Eigen::Vector3d ear_mid = 0.5 * (b.joint(JointId::kEarLeft) + b.joint(JointId::kEarRight));
  const Eigen::Vector3d face_mid =
      (b.joint(JointId::kNose) + 0.5 * (b.joint(JointId::kEyeLeft) + b.joint(JointId::kEyeRight))) / 2.0;
  double face_lever = 0, ear_lever = 0;
  const auto f_face = perpendicular(face_mid - ear_mid, s.axis, &face_lever);
  const auto f_ears = perpendicular(s.axis.cross(b.joint(JointId::kEarRight) - b.joint(JointId::kEarLeft)),
                                    s.axis, &ear_lever);
  if (!f_face && !f_ears) return std::nullopt;
  const double var_face = f_face ? 0.875 * noise * noise / (face_lever * face_lever) : 0.0;
  const double var_ears = f_ears ? 2.0 * noise * noise / (ear_lever * ear_lever) : 0.0;
  if (f_face && f_ears) {
    const double delta = core::signedAngleAbout(s.axis, *f_ears, *f_face);
    const double turn = delta * var_ears / (var_face + var_ears);
    s.face = std::cos(turn) * *f_ears + std::sin(turn) * s.axis.cross(*f_ears);
    s.face_sigma_rad = std::sqrt(var_face * var_ears / (var_face + var_ears));
  } else {
    s.face = f_face ? *f_face : *f_ears;
    s.face_sigma_rad = std::sqrt(f_face ? var_face : var_ears);
  }
  double clavicles = 0;
  s.torso = perpendicular(s.axis.cross(b.joint(JointId::kClavicleRight) - b.joint(JointId::kClavicleLeft)),
                          s.axis, &clavicles);
  if (s.torso) s.torso_sigma_rad = noise * std::sqrt(2.0) / clavicles;
  return s;
}

core::ScanFrame scanFrameFrom(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                              const Eigen::Vector3d& face, const std::optional<Eigen::Vector3d>& torso,
                              ArterySide side, double artery_angle) {
  const Eigen::Vector3d x = axis.normalized();
  Eigen::Vector3d f = face - face.dot(x) * x;
  if (!(f.norm() > 1e-9)) f = x.unitOrthogonal();
  f.normalize();
  core::ScanFrame frame;
  frame.origin_m = origin;
  if (torso)
    if (const auto t = perpendicular(*torso, x)) frame.head_angle_rad = core::signedAngleAbout(x, *t, f);
  // f × x points to the patient's right (x up, f forward).
  const double s = side == ArterySide::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d y = std::cos(artery_angle) * f + s * std::sin(artery_angle) * f.cross(x);
  frame.rotation.col(0) = x;
  frame.rotation.col(1) = y.normalized();
  frame.rotation.col(2) = x.cross(frame.rotation.col(1));
  return frame;
}

std::optional<core::ScanFrame> scanFrameFromJoints(const Body& body, ArterySide side, double artery_angle) {
  const auto s = skeletonFrame(body, 1.0);
  if (!s) return std::nullopt;
  return scanFrameFrom(s->neck_m, s->axis, s->face, s->torso, side, artery_angle);
}

struct ScanFrameEstimator::State {
  OriginFilter origin;
  FaceFilter face;
  MotionFilter axis, torso;
  bool started = false, torso_started = false, surface = false;
  std::uint32_t head_reference = 0;  // the head tracker's reference the face's bias is linked to (0: none)
  std::int64_t last_usec = 0;
  double radius_m = kDefaultRadiusM;

  struct Record {
    OriginFilter::Step origin;
    MotionFilter::Step axis;
    FaceFilter::Step face;
    MotionFilter::Step torso;
    bool torso_started, surface;
    double radius_m;
  };
  std::vector<Record> history;

  Record record() const {
    // A torso not yet seen contributes nothing and cuts its run for the smoother.
    MotionFilter::Step no_torso;
    no_torso.prior_p = no_torso.post_p = MotionFilter::Mat::Identity();
    no_torso.prior_x = no_torso.post_x = MotionFilter::Vec::Zero();
    no_torso.start = true;
    return {origin.step(), axis.step(), face.step(), torso_started ? torso.step() : no_torso,
            torso_started, surface,     radius_m};
  }
};

namespace {

FrameEstimate estimateFrom(const OriginFilter::Step& origin, const MotionFilter::Step& axis,
                           const FaceFilter::Step& face, const MotionFilter::Step* torso, double radius_m,
                           bool surface, ArterySide side, double artery_angle) {
  FrameEstimate e;
  const Eigen::Vector3d f = face.post_x.head<3>();
  const std::optional<Eigen::Vector3d> t =
      torso ? std::optional<Eigen::Vector3d>(torso->post_x.head<3>()) : std::nullopt;
  e.frame = scanFrameFrom(origin.post_x.head<3>(), axis.post_x.head<3>(), f, t, side, artery_angle);
  const Eigen::Matrix3d p_origin = origin.post_p.topLeftCorner<3, 3>();
  e.origin_sigma_m = std::sqrt(p_origin.trace());
  // The facing's uncertainty about x, and a shift of the origin across the scan plane (along z), which moves
  // the skin point around the neck by shift / radius.
  const Eigen::Vector3d& x = e.frame.rotation.col(0);
  const Eigen::Vector3d f_perp = f - f.dot(x) * x;
  const Eigen::Vector3d about = x.cross(f_perp.normalized());
  const double var_face = about.dot(face.post_p.topLeftCorner<3, 3>() * about) / f_perp.squaredNorm();
  const Eigen::Vector3d& z = e.frame.rotation.col(2);
  const double var_shift = z.dot(p_origin * z) / (radius_m * radius_m);
  e.azimuth_sigma_rad = std::sqrt(var_face + var_shift);
  e.surface = surface;
  return e;
}

}  // namespace

ScanFrameEstimator::ScanFrameEstimator(const PerceptionConfig& c, ArterySide side)
    : config_(c), side_(side), state_(std::make_unique<State>()) {
  if (c.segment_shape_time_constant_s > 0.0) {
    torso_segment_.emplace(
        std::vector{JointId::kNeck, JointId::kSpineChest, JointId::kClavicleLeft, JointId::kClavicleRight,
                    JointId::kShoulderLeft, JointId::kShoulderRight},
        c.segment_shape_time_constant_s, c.torso_rotation_time_constant_s, c.filter_reset_s);
    // The head turns quickly: its rotation is taken as fitted.
    head_segment_.emplace(std::vector{JointId::kHead, JointId::kNose, JointId::kEyeLeft, JointId::kEyeRight,
                                      JointId::kEarLeft, JointId::kEarRight},
                          c.segment_shape_time_constant_s, 0.0, c.filter_reset_s);
  }
}

ScanFrameEstimator::~ScanFrameEstimator() = default;
ScanFrameEstimator::ScanFrameEstimator(ScanFrameEstimator&&) noexcept = default;

void ScanFrameEstimator::reset() {
  for (auto* s : {&torso_segment_, &head_segment_})
    if (*s) (*s)->reset();
  state_->started = false;
}

std::optional<FrameEstimate> ScanFrameEstimator::predict(const Body& patient, std::int64_t timestamp_usec,
                                                         const std::optional<HeadRotation>& head) {
  Body fitted = patient;
  for (auto* s : {&torso_segment_, &head_segment_})
    if (*s) (*s)->apply(fitted, timestamp_usec);
  const auto factor = [](const std::optional<RigidSegment>& s, JointId j) {
    return s ? s->noiseFactor(j) : 1.0;
  };
  const auto sk = skeletonFrame(fitted, config_.joint_noise_m, factor(torso_segment_, JointId::kNeck),
                                factor(head_segment_, JointId::kHead));
  if (!sk) return std::nullopt;

  State& st = *state_;
  const double dt = 1e-6 * static_cast<double>(timestamp_usec - st.last_usec);
  if (!st.started || !(dt > 0.0) || dt > config_.filter_reset_s) {
    st.origin.start(
        sk->neck_m, isotropic(std::sqrt(kVagueVariance)),
        split(sk->axis, kOriginRateSigmaMps * kOriginRateSigmaMps, kAxialRateSigmaMps * kAxialRateSigmaMps),
        OriginFilter::BiasMat::Constant(config_.cylinder_depth_offset_sigma_m *
                                        config_.cylinder_depth_offset_sigma_m));
    st.axis.start(sk->axis, isotropic(std::sqrt(kVagueVariance)), isotropic(kTurnRateSigmaRadps));
    st.face.start(sk->face, isotropic(std::sqrt(kVagueVariance)), isotropic(kFaceRateSigmaRadps),
                  FaceFilter::BiasMat::Identity() * kVagueVariance);
    st.head_reference = head ? head->reference : 0;
    st.torso_started = false;
    st.started = true;
  } else {
    const Eigen::Vector3d axis = st.axis.value().normalized();
    const auto density = [](double accel) { return accel * accel; };  // q = a²·1 s
    st.origin.predict(
        dt, split(axis, density(config_.origin_accel_m_per_s2), density(config_.origin_axial_accel_m_per_s2)),
        OriginFilter::BiasMat::Constant(density(config_.cylinder_depth_offset_walk_m_per_sqrt_s)));
    st.axis.predict(dt, density(config_.axis_accel_rad_per_s2) * Eigen::Matrix3d::Identity());
    // The facing in the tracker's reference walks slowly; it starts afresh with a new reference, and jumps
    // by the link's error where the tracker renewed it.
    Eigen::Matrix3d bias_density =
        density(config_.head_bias_walk_rad_per_sqrt_s) * Eigen::Matrix3d::Identity();
    if (head && head->reference != st.head_reference) {
      bias_density += kVagueVariance / dt * Eigen::Matrix3d::Identity();
      st.head_reference = head->reference;
    } else if (head) {
      const Eigen::Matrix3d b = skew(st.face.state().tail<3>());
      bias_density += b * head->renewal_covariance_rad2 * b.transpose() / dt;
    }
    st.face.predict(dt, density(config_.face_accel_rad_per_s2) * Eigen::Matrix3d::Identity(), bias_density);
    if (st.torso_started)
      st.torso.predict(dt, density(config_.axis_accel_rad_per_s2) * Eigen::Matrix3d::Identity());
  }
  st.last_usec = timestamp_usec;
  st.origin.update(sk->neck_m, isotropic(sk->neck_sigma_m));
  st.axis.update(sk->axis, isotropic(sk->axis_sigma_rad));
  st.face.update(sk->face, isotropic(sk->face_sigma_rad));
  if (head) {
    // The tracker's rotation takes the face now to where it faced in the reference, the bias b:
    // to_reference·f − b = 0, its error a small rotation of to_reference·f.
    const Eigen::Vector3d turned = head->to_reference * st.face.value();
    const Eigen::Matrix3d s = skew(turned);
    const Eigen::Matrix3d r =
        s * head->covariance_rad2 * s.transpose() + kHeadFloorVariance * Eigen::Matrix3d::Identity();
    st.face.update<3>(head->to_reference, Eigen::Vector3d::Zero(), r, -Eigen::Matrix3d::Identity());
  }
  if (sk->torso) {
    if (!st.torso_started)
      st.torso.start(*sk->torso, isotropic(std::sqrt(kVagueVariance)), isotropic(kTurnRateSigmaRadps));
    st.torso_started = true;
    st.torso.update(*sk->torso, isotropic(sk->torso_sigma_rad));
  }
  st.surface = false;
  return estimateFrom(st.origin.step(), st.axis.step(), st.face.step(),
                      st.torso_started ? &st.torso.step() : nullptr, st.radius_m, false, side_,
                      config_.artery_angle_rad);
}

FrameEstimate ScanFrameEstimator::correct(const std::optional<NeckCylinder>& cylinder) {
  State& st = *state_;
  if (cylinder) {
    // The fit fixes the axis's direction, and its position across the camera's view; in depth (along the
    // view, ⊥ the axis) it is offset by the short-arc bias (neck_cylinder.hpp), a state of its own that the
    // skeleton's NECK anchors: the surface tells how the neck moves in depth, the skeleton where it is.
    const Eigen::Matrix<double, 3, 2> b = cylinder->perpendicular();
    if (const auto view = perpendicular(cylinder->point_m, cylinder->axis)) {  // the camera is at 0
      const Eigen::Vector3d lateral = cylinder->axis.cross(*view);
      Eigen::Matrix<double, 2, 3> h;
      h << lateral.transpose(), view->transpose();
      const Eigen::Matrix2d in_basis = h * b;
      Eigen::Matrix2d r = in_basis * cylinder->point_covariance_m2 * in_basis.transpose();
      r(1, 1) += config_.cylinder_depth_floor_m * config_.cylinder_depth_floor_m;
      st.origin.update<2>(h, h * cylinder->point_m, r, Eigen::Vector2d(0.0, 1.0));
    }
    st.axis.update<2>(b.transpose(), Eigen::Vector2d::Zero(), cylinder->axis_covariance_rad2);
    st.radius_m = cylinder->radius_m;
    st.surface = true;
  }
  if (keep_history_) st.history.push_back(st.record());
  return estimateFrom(st.origin.step(), st.axis.step(), st.face.step(),
                      st.torso_started ? &st.torso.step() : nullptr, st.radius_m, st.surface, side_,
                      config_.artery_angle_rad);
}

std::vector<FrameEstimate> ScanFrameEstimator::smoothed() const {
  auto records = state_->history;
  OriginFilter::smooth(records, [](State::Record& r) -> OriginFilter::Step& { return r.origin; });
  MotionFilter::smooth(records, [](State::Record& r) -> MotionFilter::Step& { return r.axis; });
  FaceFilter::smooth(records, [](State::Record& r) -> FaceFilter::Step& { return r.face; });
  MotionFilter::smooth(records, [](State::Record& r) -> MotionFilter::Step& { return r.torso; });
  std::vector<FrameEstimate> out;
  out.reserve(records.size());
  for (const auto& r : records)
    out.push_back(estimateFrom(r.origin, r.axis, r.face, r.torso_started ? &r.torso : nullptr, r.radius_m,
                               r.surface, side_, config_.artery_angle_rad));
  return out;
}

}  // namespace sonopath::perception
