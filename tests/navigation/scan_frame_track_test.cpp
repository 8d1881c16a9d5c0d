#include "sonopath/navigation/scan_frame_track.hpp"

#include <gtest/gtest.h>

#include "sonopath/core/so3.hpp"

using namespace sonopath;
using navigation::FramePose;
using navigation::ScanFrameTrack;

namespace {

// A frame moving at 0.1 m/s and turning at 0.5 rad/s, like a patient turning the head while drifting.
FramePose truth(double t) {
  return {Eigen::Vector3d(0.5 + 0.1 * t, 0.02 * t, 0.3),
          Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * t, Eigen::Vector3d(0.2, 1, 0).normalized()))};
}

}  // namespace

TEST(ScanFrameTrack, ExtrapolatesConstantMotionBetweenUpdates) {
  ScanFrameTrack track({});
  double t = 0;
  for (; t < 2.0; t += 1.0 / 30) ASSERT_TRUE(track.accept(t, truth(t)));
  const double last = t - 1.0 / 30;
  EXPECT_LT((track.linearVelocity() - Eigen::Vector3d(0.1, 0.02, 0)).norm(), 1e-5);
  // Up to the horizon (a camera period plus latency) the motion is extrapolated exactly.
  for (double d : {0.005, 0.02, 1.0 / 30, 0.15}) {
    const FramePose p = track.predict(last + d), want = truth(last + d);
    EXPECT_LT((p.origin_m - want.origin_m).norm(), 1e-6) << d;
    EXPECT_LT(core::orientationError(p.orientation, want.orientation).norm(), 1e-5) << d;
  }
}

TEST(ScanFrameTrack, SaturatesStalesAndRejectsOldFrames) {
  ScanFrameTrack::Params p;
  ScanFrameTrack track(p);
  EXPECT_FALSE(track.available(0.0));
  double last = 0;
  for (int i = 0; i < 20; ++i) track.accept(last = 0.05 * i, truth(0.05 * i));
  // Past the horizon the prediction slows down and holds still after 2H, at 1.5H of motion.
  const FramePose a = track.predict(last + 2 * p.horizon_s), b = track.predict(last + 5.0);
  EXPECT_LT((a.origin_m - b.origin_m).norm(), 1e-12);
  EXPECT_NEAR((a.origin_m - truth(last).origin_m).norm(), track.linearVelocity().norm() * 1.5 * p.horizon_s,
              1e-12);
  const double mid = (track.predict(last + 1.5 * p.horizon_s).origin_m - truth(last).origin_m).norm();
  EXPECT_NEAR(mid, track.linearVelocity().norm() * 1.375 * p.horizon_s, 1e-12);
  EXPECT_TRUE(track.available(last + p.stale_after_s - 1e-9));
  EXPECT_FALSE(track.available(last + p.stale_after_s + 1e-6));
  EXPECT_FALSE(track.accept(last, truth(last)));  // not newer
  EXPECT_FALSE(track.accept(0.5, truth(0.5)));
  // After a gap longer than the stale time the old motion is forgotten.
  ASSERT_TRUE(track.accept(3.0, truth(3.0)));
  EXPECT_TRUE(track.linearVelocity().isZero());
  EXPECT_LT((track.predict(3.2).origin_m - truth(3.0).origin_m).norm(), 1e-12);
}
