#pragma once
// The head's rotation from its surface (docs/conventions.md, "Head rotation"): the skeleton's face joints
// give the facing to about 4° a frame at 1 cm of joint noise, too little to follow a head turn in a few
// frames, while the depth camera sees the face and skull to a millimetre. Each frame's head points are
// registered to a reference frame's by point-to-plane ICP, which measures how far the head has turned since
// then to about a degree (against ≈ 4° a frame); where it faced in the reference is left to the frame
// estimate, which learns it against the skeleton (scan_frame_estimator.hpp). Two registrations of the same
// model, tested against each other: HeadTracker's own (a uniform grid for the correspondences, Gauss–Newton
// with robust weights; allocation-free once reserved, what every frame runs) and registerHeadIcp, PCL's
// IterativeClosestPointWithNormals (the reference,
// instrumentation/include/sonopath/instrumentation/head_icp.hpp, not in the library).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "sonopath/perception/cylinder_crop.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

struct HeadRotation {
  // Takes the head's directions now to where they pointed in the reference frame: d_ref = to_reference·d.
  Eigen::Matrix3d to_reference = Eigen::Matrix3d::Identity();
  // Covariance of the rotation's error (a small rotation vector, camera frame, rad²): the fit's own
  // statistics with the config's floor added.
  Eigen::Matrix3d covariance_rad2 = Eigen::Matrix3d::Zero();
  // When this frame renewed the reference (the head turned head_renew_rad from it), the error of the link to
  // the one before, which every later frame shares; zero otherwise.
  Eigen::Matrix3d renewal_covariance_rad2 = Eigen::Matrix3d::Zero();
  // Which reference: a new one (after a reset or a lost head) is not linked to the ones before.
  std::uint32_t reference = 0;
  int points = 0;    // head points registered
  double rms_m = 0;  // of their point-to-plane residuals
};

// A rigid registration: moving·p ≈ the fixed cloud's surface.
struct HeadRegistration {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_covariance_rad2 = Eigen::Matrix3d::Zero();
  int matched = 0;   // moving points with a fixed point within the correspondence distance
  double rms_m = 0;  // of the matched points' point-to-plane residuals
};

// Places `crop` around the head: a cylinder about the NECK→HEAD line from head_below_m under HEAD to
// head_above_m over it (the neck below twists less than the head turns). Its exclusions (other people's
// hands, the robot's capsules, as in the neck's crop) are the caller's.
void placeHeadCrop(const Body& patient, const PerceptionConfig& config, CylinderCrop& crop);

class HeadTracker {
 public:
  // Reserves what track() needs: it allocates nothing.
  explicit HeadTracker(const PerceptionConfig& config);
  // The next head seen becomes the reference.
  void reset();
  // This frame's head points (headCrop); nullopt when they do not register (too few, a poor fit) — after
  // head_max_misses such frames in a row the head counts as lost and the next one seen is a new reference.
  // Each registration starts where the head's last frame-to-frame motion, kept up, would have taken it.
  std::optional<HeadRotation> track(const Cloud& head, std::int64_t timestamp_usec);

  // One registration of `moving` onto the current reference (tests).
  std::optional<HeadRegistration> registerToReference(const Cloud& moving, const HeadRegistration& guess);

 private:
  // Points sorted into a uniform grid of cubic cells over their bounding box (counting-sorted: cell c holds
  // order[start[c], start[c + 1])), for the neighbours of a point without a tree or an allocation.
  struct Grid {
    std::vector<Eigen::Vector3d> points;
    std::vector<int> start, order;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3i size = Eigen::Vector3i::Zero();
    double cell_m = 0;

    void reserve(std::size_t points);
    void build(double cell_m);  // over `points`
    std::size_t cellOf(const Eigen::Vector3i& c) const;
    // visit(index, squared distance) for each point within one cell's size of p.
    template <typename Visit>
    void forEachNear(const Eigen::Vector3d& p, Visit visit) const;
    int nearest(const Eigen::Vector3d& p) const;  // within a cell's size, or -1
  };

  void takeReference(const Cloud& head);

  PerceptionConfig config_;
  // The reference: points thinned to head_reference_points, their normals (from the denser normal_ cloud),
  // in a grid of cell size head_correspondence_m.
  Grid reference_, normal_;
  std::vector<Eigen::Vector3d> ref_normals_;
  std::vector<char> ref_usable_;         // a normal, not on the view's edge: a match to it counts
  std::vector<Eigen::Vector3d> moving_;  // this frame's thinned points
  bool has_reference_ = false;
  std::uint32_t reference_id_ = 0;
  // The last registration to the current reference (the next one's start), and the current reference's
  // rotation to the first one of this track (a reference renewed as the head turns away from it).
  HeadRegistration last_;
  Eigen::Matrix3d base_ = Eigen::Matrix3d::Identity();
  // The head's last motion between registered frames (camera frame, this frame's points to the last's) and
  // how long it took; has_motion_ false until two frames in a row registered.
  Eigen::Matrix3d motion_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d motion_translation_m_ = Eigen::Vector3d::Zero();
  double motion_s_ = 0;
  bool has_motion_ = false;
  std::int64_t last_usec_ = 0;
  int misses_ = 0;
};

}  // namespace sonopath::perception
