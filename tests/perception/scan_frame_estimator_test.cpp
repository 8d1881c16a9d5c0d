#include "scan_frame_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sonopath/core/random_vector.hpp"

using namespace sonopath::perception;

namespace {

// Upright patient facing +x, left = +y, up = +z; head yawed by `yaw` (+ toward the left).
Body patient(double yaw = 0.0) {
  Body b;
  b.id = 1;
  b.joints_m.fill(Eigen::Vector3d(0, 0, -0.3));
  const Eigen::AngleAxisd turn(yaw, Eigen::Vector3d::UnitZ());
  b.joint(JointId::kNeck) = {0, 0, 0};
  b.joint(JointId::kHead) = {0, 0, 0.17};
  b.joint(JointId::kNose) = turn * Eigen::Vector3d(0.1, 0, 0.2);
  b.joint(JointId::kEyeLeft) = turn * Eigen::Vector3d(0.08, 0.03, 0.22);
  b.joint(JointId::kEyeRight) = turn * Eigen::Vector3d(0.08, -0.03, 0.22);
  b.joint(JointId::kEarLeft) = turn * Eigen::Vector3d(0, 0.075, 0.2);
  b.joint(JointId::kEarRight) = turn * Eigen::Vector3d(0, -0.075, 0.2);
  b.joint(JointId::kClavicleLeft) = {0.02, 0.045, -0.05};
  b.joint(JointId::kClavicleRight) = {0.02, -0.045, -0.05};
  return b;
}

void expectVec(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_LT((a - b).norm(), 1e-9) << a.transpose();
}

}  // namespace

TEST(ScanFrame, AxesFromJointPositions) {
  const auto f = scanFrameFromJoints(patient(), ArterySide::kRight, M_PI / 3);
  ASSERT_TRUE(f);
  expectVec(f->origin_m, {0, 0, 0});
  expectVec(f->rotation.col(0), {0, 0, 1});                    // toward HEAD
  expectVec(f->rotation.col(1), {0.5, -std::sqrt(3) / 2, 0});  // 60° from the face to the patient's right
  expectVec(f->rotation.col(2), {std::sqrt(3) / 2, 0.5, 0});   // z = x × y
  EXPECT_NEAR(f->head_angle_rad, 0.0, 1e-9);
  EXPECT_TRUE(f->rotation.isUnitary(1e-12));
  EXPECT_NEAR(f->rotation.determinant(), 1.0, 1e-12);
}

TEST(ScanFrame, LeftSideMirrors) {
  const auto f = scanFrameFromJoints(patient(), ArterySide::kLeft, M_PI / 3);
  ASSERT_TRUE(f);
  expectVec(f->rotation.col(1), {0.5, std::sqrt(3) / 2, 0});
  EXPECT_NEAR(f->rotation.determinant(), 1.0, 1e-12);
}

TEST(ScanFrame, TurnsWithTheHead) {
  const double yaw = 30.0 * M_PI / 180.0;
  const auto f = scanFrameFromJoints(patient(yaw), ArterySide::kRight, M_PI / 3);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->head_angle_rad, yaw, 1e-9);  // α_head
  // y = R_x(α_head − α_artery) applied to the torso's forward direction.
  const Eigen::Vector3d expected =
      Eigen::AngleAxisd(yaw - M_PI / 3, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  expectVec(f->rotation.col(1), expected);
}

TEST(ScanFrame, DegenerateSkeleton) {
  auto b = patient();
  b.joint(JointId::kHead) = b.joint(JointId::kNeck);
  EXPECT_FALSE(scanFrameFromJoints(b, ArterySide::kRight, M_PI / 3));
}

namespace {

Body jittered(const Body& b, std::mt19937& rng, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  Body out = b;
  for (auto& p : out.joints_m) p += sonopath::core::randomVector3(g, rng);
  return out;
}

Body stillPatient() {
  Body still = patient();
  still.joint(JointId::kSpineChest) = {0.0, 0.0, -0.3};
  still.joint(JointId::kShoulderLeft) = {-0.01, 0.18, -0.08};
  still.joint(JointId::kShoulderRight) = {-0.01, -0.18, -0.08};
  return still;
}

// The neck's cylinder as a fit would give it: the true axis through NECK, with the fit's usual covariance.
NeckCylinder trueCylinder(const Body& b, const PerceptionConfig& c) {
  NeckCylinder cyl;
  cyl.point_m = b.joint(JointId::kNeck);
  cyl.axis = (b.joint(JointId::kHead) - cyl.point_m).normalized();
  cyl.radius_m = 0.055;
  cyl.point_covariance_m2 = c.cylinder_point_floor_m * c.cylinder_point_floor_m * Eigen::Matrix2d::Identity();
  cyl.axis_covariance_rad2 =
      c.cylinder_axis_floor_rad * c.cylinder_axis_floor_rad * Eigen::Matrix2d::Identity();
  return cyl;
}

constexpr std::int64_t kStartUsec = 1'000'000, kFrameUsec = 33'333;

}  // namespace

TEST(ScanFrameEstimator, SkeletonUncertaintyComesFromTheJointsLeverArms) {
  const auto s = skeletonFrame(patient(), 0.01);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->neck_sigma_m, 0.01);
  EXPECT_NEAR(s->axis_sigma_rad, 0.01 * std::sqrt(2.0) / 0.17, 1e-12);  // NECK→HEAD is 17 cm
  // Face (9 cm lever) and ear line (15 cm) combined: smaller than either alone.
  const double face = 0.01 * std::sqrt(0.875) / 0.09, ears = 0.01 * std::sqrt(2.0) / 0.15;
  EXPECT_NEAR(s->face_sigma_rad, face * ears / std::hypot(face, ears), 1e-9);
  expectVec(s->face, {1, 0, 0});
}

// The uncertainty falls as frames come in and a frame becomes trusted when it is small enough: with the
// cylinder in a few frames, from the skeleton alone far later; a reset starts over.
TEST(ScanFrameEstimator, UncertaintyFallsWithFramesAndFasterWithTheSurface) {
  PerceptionConfig c;
  c.joint_noise_m = 0.007;
  const auto framesToTrust = [&](bool surface) {
    ScanFrameEstimator est(c, ArterySide::kRight);
    std::mt19937 rng(3);
    const Body still = stillPatient();
    double last_sigma = 1e9;
    for (int k = 0; k < 300; ++k) {
      const auto p = est.predict(jittered(still, rng, c.joint_noise_m), kStartUsec + kFrameUsec * k);
      EXPECT_TRUE(p);
      const auto e = est.correct(surface ? std::optional(trueCylinder(still, c)) : std::nullopt);
      EXPECT_EQ(e.surface, surface);
      if (k < 10) {
        EXPECT_LT(e.origin_sigma_m, last_sigma);
      }
      last_sigma = e.origin_sigma_m;
      if (e.origin_sigma_m <= c.max_origin_sigma_m && e.azimuth_sigma_rad <= c.max_azimuth_sigma_rad)
        return k + 1;
    }
    return 1000;
  };
  const int with_surface = framesToTrust(true), alone = framesToTrust(false);
  // Measured: 27 frames with the surface, 28 without, at 7 mm joint noise. The surface fixes only the
  // origin across the view and its motion in depth; its mean depth and its place along the axis, the
  // skeleton's, decide (and the rigid segments, which steady the joints once their shapes are learned:
  // kShapeFrames).
  EXPECT_LE(with_surface, 35);
  EXPECT_GT(alone, with_surface);

  ScanFrameEstimator est(c, ArterySide::kRight);
  est.predict(patient(), kStartUsec);
  const double first = est.correct(std::nullopt).origin_sigma_m;
  EXPECT_NEAR(first, std::sqrt(3.0) * c.joint_noise_m, 1e-4);  // one NECK measurement
  est.predict(patient(), kStartUsec + kFrameUsec);
  EXPECT_LT(est.correct(std::nullopt).origin_sigma_m, first);
  est.reset();
  est.predict(patient(), kStartUsec + 2 * kFrameUsec);
  EXPECT_NEAR(est.correct(std::nullopt).origin_sigma_m, first, 1e-4);
  // A gap longer than reset_s restarts it too, and so does time running backwards.
  est.predict(patient(), kStartUsec + 2 * kFrameUsec + static_cast<std::int64_t>(1e6 * c.filter_reset_s) + 1);
  EXPECT_NEAR(est.correct(std::nullopt).origin_sigma_m, first, 1e-4);
}

// Across the neck's axis and the camera's view the cylinder decides the origin; along the axis the skeleton,
// and in depth too while the fit's offset is unknown (one frame); the axis is the cylinder's.
TEST(ScanFrameEstimator, TheCylinderPinsTheOriginAcrossTheView) {
  PerceptionConfig c;
  ScanFrameEstimator est(c, ArterySide::kRight);
  Body seated = patient();  // 85 cm in front of the camera, which is at 0
  for (auto& j : seated.joints_m) j += Eigen::Vector3d(0.85, 0.1, 0.0);
  NeckCylinder cyl = trueCylinder(seated, c);
  cyl.axis = Eigen::Vector3d(0.02, 0.0, 1.0).normalized();  // 1.1° off the skeleton's
  Eigen::Vector3d view = cyl.point_m - cyl.point_m.dot(cyl.axis) * cyl.axis;
  view.normalize();
  const Eigen::Vector3d lateral = cyl.axis.cross(view);
  Body b = seated;  // the skeleton 2 cm aside, 1.5 cm deeper, 1 cm higher
  b.joint(JointId::kNeck) += 0.02 * lateral + 0.015 * view + 0.01 * cyl.axis;
  est.predict(b, kStartUsec);
  const auto e = est.correct(cyl);
  EXPECT_TRUE(e.surface);
  const Eigen::Vector3d d = e.frame.origin_m - cyl.point_m;
  EXPECT_LT(std::abs(d.dot(lateral)), 0.002);  // on the axis within its σ
  // In depth the fit is offset by what its first frame cannot know (the short-arc bias, prior σ
  // cylinder_depth_offset_sigma_m): one frame's depth is mostly the skeleton's, weighed by the variances.
  const double offset_var = c.cylinder_depth_offset_sigma_m * c.cylinder_depth_offset_sigma_m +
                            c.cylinder_depth_floor_m * c.cylinder_depth_floor_m +
                            c.cylinder_point_floor_m * c.cylinder_point_floor_m;
  const double neck_var = c.joint_noise_m * c.joint_noise_m;
  EXPECT_NEAR(d.dot(view), 0.015 * offset_var / (offset_var + neck_var), 0.001);
  EXPECT_NEAR(d.dot(cyl.axis), 0.01, 0.002);  // along the axis the skeleton's alone
  EXPECT_LT(std::acos(e.frame.rotation.col(0).dot(cyl.axis)), 0.005);
}

// The fitted axis is deeper than the true one by an offset it does not know (the short-arc bias), but it
// follows the neck's motion in depth: the offset is learned against the skeleton, so the origin keeps the
// skeleton's mean depth, and the surface pins the rate, which the skeleton alone leaves loose at the ends of
// a recording.
TEST(ScanFrameEstimator, TheSurfaceTracksDepthTheSkeletonPlacesIt) {
  PerceptionConfig c;  // 10 mm joint noise
  struct Run {
    double mean_error_m = 0, rms_error_m = 0, end_sigma_m = 0;
  };
  const auto run = [&](bool surface, double offset_m) {
    ScanFrameEstimator est(c, ArterySide::kRight);
    est.keepHistory(true);
    std::mt19937 rng(11);
    std::normal_distribution<double> fit_noise(0.0, 0.001);
    std::vector<Eigen::Vector3d> truth;
    for (int k = 0; k < 12; ++k) {  // 0.4 s: the patient leans toward the camera at 2 cm/s
      Body b = patient();
      const double depth_m = 0.02 * 1e-6 * static_cast<double>(kFrameUsec * k);
      for (auto& j : b.joints_m) j += Eigen::Vector3d(0.85 - depth_m, 0.1, 0.0);
      truth.push_back(b.joint(JointId::kNeck));
      NeckCylinder cyl = trueCylinder(b, c);
      cyl.point_m += Eigen::Vector3d(offset_m + fit_noise(rng), 0.0, 0.0);
      est.predict(jittered(b, rng, c.joint_noise_m), kStartUsec + kFrameUsec * k);
      est.correct(surface ? std::optional(cyl) : std::nullopt);
    }
    const auto frames = est.smoothed();
    Run r;
    const double n = static_cast<double>(frames.size());
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const double e = frames[k].frame.origin_m.x() - truth[k].x();  // the camera looks along x here
      r.mean_error_m += e / n, r.rms_error_m += e * e / n;
    }
    r.rms_error_m = std::sqrt(r.rms_error_m);
    r.end_sigma_m = std::max(frames.front().origin_sigma_m, frames.back().origin_sigma_m);
    return r;
  };
  const Run with_surface = run(true, 0.008), unbiased = run(true, 0.0), alone = run(false, 0.0);
  // The same noise: an 8 mm deeper fit moves the origin by a fraction of a millimetre.
  EXPECT_LT(std::abs(with_surface.mean_error_m - unbiased.mean_error_m), 0.001);
  EXPECT_LT(with_surface.end_sigma_m, alone.end_sigma_m - 0.0005);
  EXPECT_LT(with_surface.rms_error_m, std::max(alone.rms_error_m, with_surface.end_sigma_m));
}

// Offline, the smoother gives the first frames the whole recording's estimate: their uncertainty and
// their error are those of the middle, where the live estimate's first frames have only themselves.
TEST(ScanFrameEstimator, SmoothingGivesEarlyFramesTheWholeRecording) {
  PerceptionConfig c;
  ScanFrameEstimator est(c, ArterySide::kRight);
  est.keepHistory(true);
  std::mt19937 rng(5);
  const Body still = stillPatient();
  const auto truth = scanFrameFromJoints(still, ArterySide::kRight, c.artery_angle_rad);
  std::vector<FrameEstimate> live;
  for (int k = 0; k < 30; ++k) {
    est.predict(jittered(still, rng, c.joint_noise_m), kStartUsec + kFrameUsec * k);
    live.push_back(est.correct(trueCylinder(still, c)));
  }
  const auto smoothed = est.smoothed();
  ASSERT_EQ(smoothed.size(), live.size());
  EXPECT_LT(smoothed.front().origin_sigma_m, 0.6 * live.front().origin_sigma_m);
  EXPECT_LT(smoothed.front().azimuth_sigma_rad, 0.8 * live.front().azimuth_sigma_rad);
  EXPECT_NEAR(smoothed.back().origin_sigma_m, live.back().origin_sigma_m, 1e-9);  // the last is the same
  double live_err = 0, smooth_err = 0;
  for (int k = 0; k < 5; ++k) {
    live_err += (live[k].frame.origin_m - truth->origin_m).norm();
    smooth_err += (smoothed[k].frame.origin_m - truth->origin_m).norm();
  }
  EXPECT_LT(smooth_err, live_err);
  // A reset cuts the recording into runs smoothed on their own.
  est.reset();
  est.predict(still, kStartUsec + kFrameUsec * 31);
  est.correct(std::nullopt);
  const auto cut = est.smoothed();
  ASSERT_EQ(cut.size(), 31u);
  EXPECT_NEAR(cut.back().origin_sigma_m, std::sqrt(3.0) * c.joint_noise_m, 1e-4);
}

// The origin (NECK) and the x-axis (to HEAD) jitter far less with the upper torso and the head fitted as
// rigid segments than with each joint alone (rigid_segment.hpp), skeleton only.
TEST(ScanFrameEstimator, RigidSegmentsSteadyTheFrame) {
  const auto jitter = [](bool segments) {
    PerceptionConfig c;
    if (!segments) c.segment_shape_time_constant_s = 0.0;
    ScanFrameEstimator est(c, ArterySide::kRight);
    const Body still = stillPatient();
    const auto truth = scanFrameFromJoints(still, ArterySide::kRight, c.artery_angle_rad);
    std::mt19937 rng(21);
    double origin = 0.0, axis = 0.0;
    int n = 0;
    for (int k = 0; k < 900; ++k) {
      est.predict(jittered(still, rng, 0.007), kStartUsec + kFrameUsec * k);
      const auto f = est.correct(std::nullopt).frame;
      if (k < 300) continue;  // shapes learned, filters settled
      origin += (f.origin_m - truth->origin_m).squaredNorm();
      axis += std::pow(std::acos(std::min(1.0, f.rotation.col(0).dot(truth->rotation.col(0)))), 2);
      ++n;
    }
    return std::make_pair(std::sqrt(origin / n), std::sqrt(axis / n));
  };
  const auto [origin_alone, axis_alone] = jitter(false);
  const auto [origin_fitted, axis_fitted] = jitter(true);
  EXPECT_LT(origin_fitted, 0.8 * origin_alone) << origin_fitted << " vs " << origin_alone << " m";
  EXPECT_LT(axis_fitted, 0.8 * axis_alone) << axis_fitted << " vs " << axis_alone << " rad";
}
