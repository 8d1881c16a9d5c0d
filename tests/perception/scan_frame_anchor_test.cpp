#include "scan_frame_anchor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "sonopath/core/random_vector.hpp"

using namespace sonopath;
using perception::ScanFrameAnchor;

namespace {

constexpr double kRate_hz = 30.0, kTau_s = 2.0, kReset_s = 0.5, kDepth_m = 0.05;

std::int64_t usec(int k) {
  return static_cast<std::int64_t>(std::llround(1e6 * k / kRate_hz));
}

// The true frame: tilted, so that no test passes by reading a world axis for the frame's y.
core::ScanFrame trueFrame(const Eigen::Vector3d& origin_m) {
  core::ScanFrame f;
  f.origin_m = origin_m;
  f.rotation =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  f.head_angle_rad = 0.3;
  return f;
}

// The scan line on the skin, 20 abscissae: its depth along the true frame's y grows along the neck (4 mm over
// the line, as a neck widens toward the shoulders), so that which abscissae are seen matters. hidden(i): not
// measured this frame.
std::vector<Eigen::Vector3d> skinOf(const core::ScanFrame& truth, std::mt19937& rng, double noise_m,
                                    const std::function<bool(int)>& hidden = {}) {
  std::normal_distribution<double> g(0.0, noise_m);
  std::vector<Eigen::Vector3d> skin;
  for (int i = 0; i < 20; ++i) {
    const double x = 0.01 + 0.003 * i;
    skin.push_back(hidden && hidden(i)
                       ? Eigen::Vector3d::Constant(NAN)
                       : Eigen::Vector3d(truth.toParent({x, kDepth_m - 0.07 * (x - 0.01), 0.0}) +
                                         core::randomVector3(g, rng)));
  }
  return skin;
}

// Per frame: the anchored and the skeleton's origin minus the true one, along the true y.
struct Track {
  std::vector<double> anchored_m, skeleton_m;
};

// truth(k): the true origin; skeleton(k): the skeleton's origin; hidden(k, i): abscissa i unseen in frame k.
Track run(int frames, const std::function<Eigen::Vector3d(int)>& truth,
          const std::function<Eigen::Vector3d(int)>& skeleton, double skin_noise_m = 0.0005,
          const std::function<bool(int, int)>& hidden = {}) {
  ScanFrameAnchor anchor(kTau_s, kReset_s);
  std::mt19937 rng(7);
  Track out;
  for (int k = 0; k < frames; ++k) {
    const core::ScanFrame t = trueFrame(truth(k));
    core::ScanFrame s = t;
    s.origin_m = skeleton(k);
    const auto skin = skinOf(t, rng, skin_noise_m, [&](int i) { return hidden && hidden(k, i); });
    const core::ScanFrame a = anchor.update(s, skin, usec(k));
    const Eigen::Vector3d y = t.rotation.col(1);
    out.anchored_m.push_back(y.dot(a.origin_m - t.origin_m));
    out.skeleton_m.push_back(y.dot(s.origin_m - t.origin_m));
  }
  return out;
}

// RMS of the change over `lag` frames from frame `from` on: the wander that navigation carries into x_d.
double wanderRms(const std::vector<double>& v, int lag, int from) {
  double s = 0.0;
  int n = 0;
  for (std::size_t k = static_cast<std::size_t>(from + lag); k < v.size(); ++k, ++n)
    s += std::pow(v[k] - v[k - static_cast<std::size_t>(lag)], 2);
  return std::sqrt(s / n);
}

}  // namespace

TEST(ScanFrameAnchor, ZeroTimeConstantKeepsTheSkeletonsFrame) {
  ScanFrameAnchor anchor(0.0, kReset_s);
  std::mt19937 rng(3);
  for (int k = 0; k < 60; ++k) {
    const core::ScanFrame truth = trueFrame({0.1, 0.2, 0.3});
    core::ScanFrame skeleton = truth;
    skeleton.origin_m += Eigen::Vector3d(0.004, -0.003, 0.002) * std::sin(k);
    const core::ScanFrame a = anchor.update(skeleton, skinOf(truth, rng, 0.001), usec(k));
    EXPECT_EQ(a.origin_m, skeleton.origin_m);
    EXPECT_EQ(anchor.correctionM(), 0.0);
  }
}

// The skeleton's origin wandering as the filtered NECK joint does: 3 mm, correlated over 0.3 s.
std::vector<Eigen::Vector3d> wanderingOrigin(const Eigen::Vector3d& o, int frames) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const double a = std::exp(-1.0 / (kRate_hz * 0.3)), sigma_m = 0.003;
  std::vector<Eigen::Vector3d> w(1, Eigen::Vector3d::Zero());
  for (int k = 1; k < frames; ++k)
    w.push_back(a * w.back() + std::sqrt(1 - a * a) * sigma_m * core::randomVector3(g, rng));
  for (auto& p : w) p += o;
  return w;
}

constexpr int kHalfSecond = 15, kSettled = 90;

// Over still skin the anchored origin keeps only the skeleton's wander slower than the time constant, and
// no bias.
TEST(ScanFrameAnchor, SteadiesAWanderingOriginOverStillSkin) {
  const Eigen::Vector3d o(0.1, 0.2, 0.3);
  const auto skeleton = wanderingOrigin(o, 900);
  const Track t = run(
      900, [&](int) { return o; }, [&](int k) { return skeleton[k]; });

  const double wander_s = wanderRms(t.skeleton_m, kHalfSecond, kSettled);
  const double wander_a = wanderRms(t.anchored_m, kHalfSecond, kSettled);
  EXPECT_GT(wander_s, 0.003);                                             // the test does wander
  EXPECT_LT(wander_a, 0.2 * wander_s) << wander_a << " vs " << wander_s;  // measured 0.57 of 3.9 mm

  double mean_a = 0, mean_s = 0;
  for (std::size_t k = kSettled; k < t.anchored_m.size(); ++k) {
    mean_a += t.anchored_m[k];
    mean_s += t.skeleton_m[k];
  }
  EXPECT_NEAR(mean_a / 810, mean_s / 810, 0.0005);  // over the long run the skeleton places the origin
}

// The probe hides a stretch of five abscissae that moves along the line, and for a third of a second now and
// then the frame has no skin at all: the seen abscissae still hold the origin (each against its own depth, so
// the neck's taper does not leak in), and the short blind spells only let the skeleton's wander through.
TEST(ScanFrameAnchor, HoldsWhileTheProbeHidesPartOfTheLine) {
  const Eigen::Vector3d o(0.1, 0.2, 0.3);
  const auto skeleton = wanderingOrigin(o, 900);
  const auto hidden = [](int k, int i) {
    const int at = (k / 6) % 20;
    return (i >= at && i < at + 5) || k % 90 >= 80;
  };
  const Track t = run(
      900, [&](int) { return o; }, [&](int k) { return skeleton[k]; }, 0.0005, hidden);
  const double wander_s = wanderRms(t.skeleton_m, kHalfSecond, kSettled);
  const double wander_a = wanderRms(t.anchored_m, kHalfSecond, kSettled);
  EXPECT_LT(wander_a, 0.35 * wander_s) << wander_a << " vs " << wander_s;
}

// The neck moves 2 cm along y in a second and the filtered skeleton lags it (first order, 0.2 s): the skin
// carries the anchored origin along.
TEST(ScanFrameAnchor, FollowsTheSkinWhenTheNeckMoves) {
  const Eigen::Vector3d o(0.1, 0.2, 0.3);
  const Eigen::Vector3d y = trueFrame(o).rotation.col(1);
  const auto truth = [&](int k) {
    const double s = std::clamp((k / kRate_hz - 5.0) / 1.0, 0.0, 1.0);
    return Eigen::Vector3d(o + 0.02 * s * y);
  };
  std::vector<Eigen::Vector3d> lagged(1, o);
  for (int k = 1; k < 360; ++k)
    lagged.push_back(truth(k) + std::exp(-1.0 / (kRate_hz * 0.2)) * (lagged.back() - truth(k)));
  const Track t = run(
      360, truth, [&](int k) { return lagged[k]; }, 0.0);

  double worst_a = 0, worst_s = 0;
  for (std::size_t k = 0; k < t.anchored_m.size(); ++k) {
    worst_a = std::max(worst_a, std::abs(t.anchored_m[k]));
    worst_s = std::max(worst_s, std::abs(t.skeleton_m[k]));
  }
  EXPECT_GT(worst_s, 0.003);
  EXPECT_LT(worst_a, 0.5 * worst_s) << worst_a << " vs " << worst_s;  // measured 1.3 of 3.7 mm
}

TEST(ScanFrameAnchor, MovesOnlyTheOriginAlongY) {
  ScanFrameAnchor anchor(kTau_s, kReset_s);
  std::mt19937 rng(5);
  const core::ScanFrame truth = trueFrame({0.1, 0.2, 0.3});
  for (int k = 0; k < 90; ++k) {
    core::ScanFrame skeleton = truth;
    skeleton.origin_m += Eigen::Vector3d(0.002, 0.004, -0.003) * (k >= 60);  // a jump the skin does not make
    const core::ScanFrame a = anchor.update(skeleton, skinOf(truth, rng, 0.0), usec(k));
    EXPECT_EQ(a.rotation, skeleton.rotation);
    EXPECT_EQ(a.head_angle_rad, skeleton.head_angle_rad);
    const Eigen::Vector3d shift = skeleton.toLocal(a.origin_m);
    EXPECT_NEAR(shift.x(), 0.0, 1e-12);
    EXPECT_NEAR(shift.z(), 0.0, 1e-12);
    EXPECT_NEAR(shift.y(), anchor.correctionM(), 1e-12);
  }
  // The jump along y is held off: the anchored origin stays where the skin says.
  EXPECT_NEAR(truth.rotation.col(1).dot(anchor.update(truth, skinOf(truth, rng, 0.0), usec(90)).origin_m -
                                        truth.origin_m),
              0.0, 0.001);
}

// Blind frames let the correction fade at the time constant (the skeleton's error it made up for is not
// this frame's); seen again, measured skin goes on averaging it away at the same rate; a gap longer than
// reset_s restarts.
TEST(ScanFrameAnchor, WithoutSkinTheCorrectionFadesAndAGapRestarts) {
  ScanFrameAnchor anchor(kTau_s, kReset_s);
  std::mt19937 rng(5);
  const core::ScanFrame truth = trueFrame({0.1, 0.2, 0.3});
  const Eigen::Vector3d y = truth.rotation.col(1);
  const double f = std::exp(-1.0 / (kRate_hz * kTau_s));  // one frame's fade
  int k = 0;
  for (; k < 300; ++k) anchor.update(truth, skinOf(truth, rng, 0.0), usec(k));
  core::ScanFrame jumped = truth;  // the skeleton jumps 4 mm along y, the skin stays
  jumped.origin_m += 0.004 * y;
  anchor.update(jumped, skinOf(truth, rng, 0.0), usec(k++));
  const double c0 = anchor.correctionM();
  EXPECT_NEAR(c0, -0.004 * f, 2e-9);  // (timestamps in whole microseconds)

  for (int n = 1; n <= 60; ++n, ++k) {  // two seconds unseen
    const core::ScanFrame a = anchor.update(jumped, {}, usec(k));
    EXPECT_NEAR(anchor.correctionM(), c0 * std::pow(f, n), 2e-9) << n;
    EXPECT_NEAR(y.dot(a.origin_m - truth.origin_m), 0.004 + anchor.correctionM(), 1e-12);
  }
  // Seen again after longer than reset_s: every abscissa rejoins at the depth the correction implies (no
  // jump), and from the next frame the fade goes on.
  const double c1 = anchor.correctionM();
  for (int n = 0; n < 60; ++n, ++k) {
    anchor.update(jumped, skinOf(truth, rng, 0.0), usec(k));
    EXPECT_NEAR(anchor.correctionM(), c1 * std::pow(f, n), 2e-9) << n;
  }

  const core::ScanFrame after = anchor.update(jumped, skinOf(truth, rng, 0.0), usec(k + 30));
  EXPECT_EQ(anchor.correctionM(), 0.0);
  EXPECT_EQ(after.origin_m, jumped.origin_m);
}

// Fits beside the probe's shadow that land on the arm (2 cm out) move the median not at all; a frame that
// measures less than half the line is blind: its scraps do not count, the correction only fades.
TEST(ScanFrameAnchor, BadFitsAndScrapsOfTheLineDoNotMoveTheOrigin) {
  ScanFrameAnchor anchor(kTau_s, kReset_s);
  std::mt19937 rng(5);
  const core::ScanFrame truth = trueFrame({0.1, 0.2, 0.3});
  const Eigen::Vector3d y = truth.rotation.col(1);
  int k = 0;
  for (; k < 300; ++k) anchor.update(truth, skinOf(truth, rng, 0.0005), usec(k));
  const double settled = anchor.correctionM();
  EXPECT_LT(std::abs(settled), 0.0002);
  for (const int end = k + 60; k < end; ++k) {
    auto skin = skinOf(truth, rng, 0.0005, [](int i) { return i < 8; });  // twelve of twenty seen
    for (int i = 8; i < 12; ++i) skin[i] -= 0.02 * y;                     // four of them on the arm
    anchor.update(truth, skin, usec(k));
    EXPECT_LT(std::abs(anchor.correctionM()), 0.001);  // measured ≤ 0.67 mm; their mean would be 6.6 mm
  }
  double held = anchor.correctionM();
  const double f = std::exp(-1.0 / (kRate_hz * kTau_s));
  for (const int end = k + 30; k < end; ++k) {
    auto skin = skinOf(truth, rng, 0.0, [](int i) { return i < 14; });  // six of twenty, all 1 cm out
    for (int i = 14; i < 20; ++i) skin[i] -= 0.01 * y;
    anchor.update(truth, skin, usec(k));
    held *= f;                                      // blind: it only fades
    EXPECT_NEAR(anchor.correctionM(), held, 1e-9);  // (timestamps in whole microseconds)
  }
}

TEST(ScanFrameAnchor, RejectsANegativeTimeConstant) {
  EXPECT_THROW(ScanFrameAnchor(-1.0, kReset_s), std::invalid_argument);
  EXPECT_THROW(ScanFrameAnchor(1.0, 0.0), std::invalid_argument);
}
