#pragma once
// The perception → control message: the newest scan frame, trajectory and hand positions, already in the
// robot base frame. Fixed-size, so that it can live in control::LatestValueBuffer and the 1 kHz thread reads
// it without allocating. Filled on the perception side by fillTrajectoryUpdate.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "sonopath/core/scan_trajectory.hpp"

namespace sonopath::navigation {

struct TrajectoryUpdate {
  static constexpr int kMaxPoints = 256;
  static constexpr int kMaxHands = 64;  // hand, tip and thumb of both hands: ten other people

  TrajectoryUpdate() {  // Eigen leaves its types uninitialised: make every message fully defined
    path_position_m.fill(Eigen::Vector3d::Zero());
    path_orientation.fill(Eigen::Quaterniond::Identity());
    hands_m.fill(Eigen::Vector3d::Zero());
  }

  double capture_time_s = 0.0;            // when the camera saw it, on the controller's clock
  std::int64_t capture_monotonic_ns = 0;  // the same instant on the host's CLOCK_MONOTONIC (latency figures)
  bool frame_valid = false;               // a settled scan frame (the skeleton was seen)
  Eigen::Vector3d frame_origin_m = Eigen::Vector3d::Zero();               // scan frame in base
  Eigen::Quaterniond frame_orientation = Eigen::Quaterniond::Identity();  // scan → base
  bool path_valid = false;                                                // the poses below are usable
  int path_points = 0;
  std::array<Eigen::Vector3d, kMaxPoints> path_position_m;      // in the scan frame
  std::array<Eigen::Quaterniond, kMaxPoints> path_orientation;  // probe → scan
  int hands = 0;
  bool hands_truncated = false;  // more than kMaxHands hand joints were in view; the rest are left out
  std::array<Eigen::Vector3d, kMaxHands> hands_m;  // other people's hand joints, base frame
};

// Converts one perception result (depth-camera frame) through the camera → base extrinsics. The trajectory's
// poses are stored relative to its own scan frame, so navigation can move them with the patient between
// updates. Throws std::invalid_argument when the trajectory has more than kMaxPoints poses.
void fillTrajectoryUpdate(const core::ScanTrajectory& perception, const Eigen::Isometry3d& base_from_camera,
                          double capture_time_s, TrajectoryUpdate& out);

}  // namespace sonopath::navigation
