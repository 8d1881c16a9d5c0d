#include "sonopath/navigation/scan_frame_track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sonopath/core/random_vector.hpp"
#include "sonopath/core/so3.hpp"

using namespace sonopath;

using navigation::ScanFrameTrack;

namespace {

// A frame moving at 0.1 m/s and turning at 0.5 rad/s, like a patient turning the head while drifting.
core::Pose truth(double t) {
  return {Eigen::Vector3d(0.5 + 0.1 * t, 0.02 * t, 0.3),
          Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * t, Eigen::Vector3d(0.2, 1, 0).normalized()))};
}

}  // namespace

TEST(ScanFrameTrack, ExtrapolatesConstantMotionBetweenUpdates) {
  ScanFrameTrack track({});
  double t = 0;
  for (; t < 5.0; t += 1.0 / 30) ASSERT_TRUE(track.accept(t, truth(t)));  // past the tracker's transient
  const double last = t - 1.0 / 30;
  EXPECT_LT((track.linearVelocity() - Eigen::Vector3d(0.1, 0.02, 0)).norm(), 1e-5);
  // Up to the horizon (a camera period plus latency) the motion is extrapolated exactly.
  for (double d : {0.005, 0.02, 1.0 / 30, 0.15}) {
    const core::Pose p = track.predict(last + d), want = truth(last + d);
    EXPECT_LT((p.position_m - want.position_m).norm(), 1e-6) << d;
    EXPECT_LT(core::orientationError(p.orientation, want.orientation).norm(), 1e-5) << d;
  }
}

// Perception's frames wobble (here 2° and 3 mm, 1σ, at 30 Hz on a still patient): the tracker's pose wobbles
// less and its velocity stays small, so the reference does not jitter.
TEST(ScanFrameTrack, AttenuatesFrameToFrameJitter) {
  ScanFrameTrack track({});
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  const core::Pose still = truth(0.0);
  double err_in = 0.0, err_out = 0.0, w_max = 0.0;
  int count = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k / 30.0;
    const Eigen::Vector3d rot = (2.0 * M_PI / 180.0) * core::randomVector3(n, rng);
    const core::Pose noisy{still.position_m + 0.003 * core::randomVector3(n, rng),
                           core::quaternionFromRotationVector(rot) * still.orientation};
    ASSERT_TRUE(track.accept(t, noisy));
    if (k < 30) continue;  // settled
    err_in += rot.squaredNorm();
    err_out += core::orientationError(track.predict(t).orientation, still.orientation).squaredNorm();
    w_max = std::max(w_max, track.angularVelocity().norm());
    ++count;
  }
  EXPECT_LT(std::sqrt(err_out / count), 0.6 * std::sqrt(err_in / count));
  EXPECT_LT(w_max, 1.0);  // rad/s; replacing the pose each frame would jump 2°/33 ms ≈ 1 rad/s
}

TEST(ScanFrameTrack, SaturatesStalesAndRejectsOldFrames) {
  ScanFrameTrack::Params p;
  ScanFrameTrack track(p);
  EXPECT_FALSE(track.available(0.0));
  double last = 0;
  for (int i = 0; i < 100; ++i) track.accept(last = 0.05 * i, truth(0.05 * i));
  // Past the horizon the prediction slows down and holds still after 2H, at 1.5H of motion.
  const core::Pose a = track.predict(last + 2 * p.horizon_s), b = track.predict(last + 5.0);
  EXPECT_LT((a.position_m - b.position_m).norm(), 1e-12);
  const Eigen::Vector3d at_last = track.predict(last).position_m;  // the tracker's estimate at the last frame
  EXPECT_LT((at_last - truth(last).position_m).norm(), 1e-4);
  EXPECT_NEAR((a.position_m - at_last).norm(), track.linearVelocity().norm() * 1.5 * p.horizon_s, 1e-12);
  const double mid = (track.predict(last + 1.5 * p.horizon_s).position_m - at_last).norm();
  EXPECT_NEAR(mid, track.linearVelocity().norm() * 1.375 * p.horizon_s, 1e-12);
  EXPECT_TRUE(track.available(last + p.stale_after_s - 1e-9));
  EXPECT_FALSE(track.available(last + p.stale_after_s + 1e-6));
  EXPECT_FALSE(track.accept(last, truth(last)));  // not newer
  EXPECT_FALSE(track.accept(0.5, truth(0.5)));
  // After a gap longer than the stale time the old motion is forgotten.
  const double after_gap = last + 1.0;
  ASSERT_TRUE(track.accept(after_gap, truth(after_gap)));
  EXPECT_TRUE(track.linearVelocity().isZero());
  EXPECT_LT((track.predict(after_gap + 0.2).position_m - truth(after_gap).position_m).norm(), 1e-12);
}
