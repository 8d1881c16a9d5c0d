#include "rigid_segment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sonopath/core/random_vector.hpp"

using namespace sonopath::perception;

namespace {

constexpr double kRate_hz = 30.0, kShape_s = 5.0, kReset_s = 0.5, kNoise_m = 0.007;

std::int64_t usec(int k) {
  return static_cast<std::int64_t>(std::llround(1e6 * k / kRate_hz));
}

const std::vector<JointId> kTorso = {JointId::kNeck,         JointId::kSpineChest,
                                     JointId::kClavicleLeft, JointId::kClavicleRight,
                                     JointId::kShoulderLeft, JointId::kShoulderRight};

// The upper torso of the simulator's seated patient (m, torso frame), moved by `pose`; other joints far off.
Body torso(const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity()) {
  Body b;
  b.id = 1;
  b.joints_m.fill(Eigen::Vector3d(0.0, 0.0, -1.0));
  b.joint(JointId::kNeck) = {0.0, 0.0, 0.75};
  b.joint(JointId::kSpineChest) = {0.0, 0.0, 0.45};
  b.joint(JointId::kClavicleLeft) = {0.02, 0.045, 0.69};
  b.joint(JointId::kClavicleRight) = {0.02, -0.045, 0.69};
  b.joint(JointId::kShoulderLeft) = {-0.01, 0.18, 0.67};
  b.joint(JointId::kShoulderRight) = {-0.01, -0.18, 0.67};
  for (auto j : kTorso) b.joint(j) = pose * b.joint(j);
  return b;
}

void jitter(Body& b, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, kNoise_m);
  for (auto& p : b.joints_m) p += sonopath::core::randomVector3(g, rng);
}

}  // namespace

TEST(RigidSegment, RejectsTooFewJointsAndBadTimeConstants) {
  EXPECT_THROW(RigidSegment({JointId::kNeck, JointId::kHead}, kShape_s, 0.0, kReset_s),
               std::invalid_argument);
  EXPECT_THROW(RigidSegment(kTorso, 0.0, 0.0, kReset_s), std::invalid_argument);
  EXPECT_THROW(RigidSegment(kTorso, kShape_s, -1.0, kReset_s), std::invalid_argument);
  EXPECT_THROW(RigidSegment(kTorso, kShape_s, 0.0, 0.0), std::invalid_argument);
}

// Without jitter a segment moving as a rigid body is reproduced exactly, whatever the motion; joints outside
// the segment are left alone.
TEST(RigidSegment, ReproducesARigidMotion) {
  RigidSegment segment(kTorso, kShape_s, 0.0, kReset_s);
  for (int k = 0; k < 60; ++k) {
    const double t = k / kRate_hz;
    const Eigen::Isometry3d pose =
        Eigen::Translation3d(0.05 * std::sin(t), 0.02 * t, -0.01 * t) *
        Eigen::AngleAxisd(0.3 * std::sin(2.0 * t), Eigen::Vector3d(1, 2, 3).normalized());
    const Body truth = torso(pose);
    Body b = truth;
    segment.apply(b, usec(k));
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_LT(
          (b.joints_m[static_cast<std::size_t>(j)] - truth.joints_m[static_cast<std::size_t>(j)]).norm(),
          1e-9)
          << "frame " << k << " joint " << j;
  }
}

// A still torso with the Kinect's jitter: NECK fitted with its five neighbours jitters half as much as alone.
// The rotation is what six joints close together fix worst; smoothing it (a torso turns slowly) helps again.
TEST(RigidSegment, AveragesTheJitterOfTheSegmentsJoints) {
  const auto neck_rms = [](double rotation_time_constant_s) {
    RigidSegment segment(kTorso, kShape_s, rotation_time_constant_s, kReset_s);
    std::mt19937 rng(5);
    const Eigen::Vector3d truth = torso().joint(JointId::kNeck);
    double sum = 0.0, raw = 0.0;
    int n = 0;
    for (int k = 0; k < 900; ++k) {
      Body b = torso();
      jitter(b, rng);
      const Eigen::Vector3d measured = b.joint(JointId::kNeck);
      segment.apply(b, usec(k));
      if (k < 300) continue;  // the shape has been learned
      sum += (b.joint(JointId::kNeck) - truth).squaredNorm();
      raw += (measured - truth).squaredNorm();
      ++n;
    }
    return std::sqrt(sum / n) / std::sqrt(raw / n);
  };
  const double per_frame = neck_rms(0.0), smoothed = neck_rms(0.5);
  EXPECT_LT(per_frame, 0.6) << per_frame;      // measured 0.49
  EXPECT_LT(smoothed, per_frame) << smoothed;  // measured 0.40: about 1/√6, the translation's share
}

// A joint far off the shape (a glitch, or a shoulder raised with the arm) is left out: it keeps its own
// position and does not drag the others.
TEST(RigidSegment, LeavesAnOutlierOut) {
  RigidSegment segment(kTorso, kShape_s, 0.0, kReset_s);
  for (int k = 0; k < 30; ++k) {
    Body b = torso();
    segment.apply(b, usec(k));
  }
  Body b = torso();
  b.joint(JointId::kShoulderLeft) += Eigen::Vector3d(0.0, 0.0, 0.10);
  const Eigen::Vector3d raised = b.joint(JointId::kShoulderLeft);
  segment.apply(b, usec(30));
  EXPECT_EQ(b.joint(JointId::kShoulderLeft), raised);
  for (auto j : kTorso) {
    if (j == JointId::kShoulderLeft) continue;
    EXPECT_LT((b.joint(j) - torso().joint(j)).norm(), 1e-9) << static_cast<int>(j);
  }
}

// A change of posture below the outlier gate (a shoulder settling 2 cm lower) is learned within a few shape
// time constants, so the fit then places that joint where it now is.
TEST(RigidSegment, LearnsAChangeOfPosture) {
  RigidSegment segment(kTorso, kShape_s, 0.0, kReset_s);
  const auto settled = [] {
    Body b = torso();
    b.joint(JointId::kShoulderRight) += Eigen::Vector3d(0.0, 0.0, -0.02);
    return b;
  };
  int k = 0;
  for (; k < 90; ++k) {
    Body b = torso();
    segment.apply(b, usec(k));
  }
  Body first = settled();
  segment.apply(first, usec(k++));
  EXPECT_GT((first.joint(JointId::kShoulderRight) - settled().joint(JointId::kShoulderRight)).norm(), 0.01);
  for (; k < 90 + static_cast<int>(4 * kShape_s * kRate_hz); ++k) {
    Body b = settled();
    segment.apply(b, usec(k));
  }
  Body b = settled();
  segment.apply(b, usec(k));
  for (auto j : kTorso) EXPECT_LT((b.joint(j) - settled().joint(j)).norm(), 0.001) << static_cast<int>(j);
}

// A gap longer than reset_s, or another body, restarts the segment: that frame passes as measured and starts
// the shape again.
TEST(RigidSegment, RestartsAfterAGapOrForAnotherBody) {
  RigidSegment segment(kTorso, kShape_s, 0.0, kReset_s);
  std::mt19937 rng(9);
  int k = 0;
  for (; k < 30; ++k) {
    Body b = torso();
    jitter(b, rng);
    segment.apply(b, usec(k));
  }
  Body after_gap = torso(Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.0, 0.0)));
  jitter(after_gap, rng);
  const Body measured = after_gap;
  segment.apply(after_gap, usec(k + 30));  // one second later
  EXPECT_EQ(after_gap.joints_m, measured.joints_m);

  Body other = torso();
  other.id = 2;
  jitter(other, rng);
  const Body other_measured = other;
  segment.apply(other, usec(k + 31));
  EXPECT_EQ(other.joints_m, other_measured.joints_m);
}
