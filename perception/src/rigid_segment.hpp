#pragma once
// Joints that move as one rigid body, measured as one (docs/conventions.md, "Rigid segments"). The Kinect's
// joints jitter by about a centimetre each, in part independently; the scan frame's origin is one of them
// (NECK) and its x-axis ends on another (HEAD), and navigation carries the trajectory with that frame, so
// their jitter after the joint filter reaches x_d and the probe force. NECK sits on the upper torso with
// SPINE_CHEST, the clavicles and the shoulders; HEAD on the head with the face joints. Each frame the
// segment's joints are fitted with one rigid motion (Umeyama, no scale) to the segment's shape, and replaced
// by the fitted positions, so each carries the segment's averaged jitter instead of its own. The shape is
// learned from the joints themselves (a running mean, then an average over `shape_time_constant_s`), so it
// follows a slow change of posture. The fit's rotation may be smoothed over `rotation_time_constant_s`: a
// torso turns slowly, and its rotation, fitted from a few joints close together, is what is noisiest. A joint
// far off the fitted shape (a shoulder raised with the arm, a tracking glitch) is left out of the fit and
// keeps its own position.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "sonopath/perception/body.hpp"

namespace sonopath::perception {

class RigidSegment {
 public:
  // At least three joints. shape_time_constant_s > 0; rotation_time_constant_s ≥ 0 (0: each frame's own);
  // reset_s: a gap between frames this long restarts the segment, as it does the joint filter.
  RigidSegment(std::vector<JointId> joints, double shape_time_constant_s, double rotation_time_constant_s,
               double reset_s);

  // Replaces the segment's joints in `body` with their fitted positions once the shape has been learned
  // (kShapeFrames); until then, and after a (re)start, it learns the shape and leaves the body as it is.
  void apply(Body& body, std::int64_t timestamp_usec);
  void reset() { started_ = false; }
  // The σ of `joint`'s position as the last apply() left it, over a single joint's: the fit averages the
  // jitter of the joints it used (σ²/n), adds that of its rotation at the joint's lever arm (reduced by the
  // rotation's smoothing) and that of the shape learned so far. 1 for a joint the fit left as measured (a
  // restart, an outlier) or that is not in the segment.
  double noiseFactor(JointId joint) const;

  // A joint whose measured position lies this far from the fitted shape is left out (m).
  static constexpr double kOutlierM = 0.05;
  // Frames the shape averages before the fitted positions replace the measured ones (its error is then a
  // fifth of a joint's).
  static constexpr int kShapeFrames = 25;
  // Joints as columns, at most every joint of a body: fixed storage, no allocation per frame.
  using Points = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kJointCount>;

 private:
  void restart(const Body& body, std::int64_t timestamp_usec);

  std::vector<JointId> joints_;
  double shape_time_constant_s_, rotation_time_constant_s_, reset_s_;
  bool started_ = false;
  int body_id_ = -1;
  int frames_ = 0;
  std::int64_t last_usec_ = 0;
  Points shape_;  // the joints in the segment's own coordinates
  Eigen::Quaterniond rotation_ = Eigen::Quaterniond::Identity();  // segment → camera, smoothed
  std::array<double, kJointCount> noise_factor_{};                // per joints_ entry
};

}  // namespace sonopath::perception
