#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "sonopath/perception/joint_id.hpp"

namespace sonopath::perception {

// One tracked person in one frame: joint positions in metres, depth-camera frame.
struct Body {
  int id = 0;
  std::array<Eigen::Vector3d, kJointCount> joints_m{};

  const Eigen::Vector3d& joint(JointId j) const { return joints_m[static_cast<std::size_t>(j)]; }
  Eigen::Vector3d& joint(JointId j) { return joints_m[static_cast<std::size_t>(j)]; }
};

// Who is who among a frame's bodies: the patient perception scans, everyone else.
struct BodyRoles {
  std::optional<std::size_t> patient;  // index into the frame's bodies
  std::vector<std::size_t> others;
};

// The skeletons of one capture, as the body-tracking offline processor writes them.
struct BodyFrame {
  int frame_id = 0;
  std::int64_t timestamp_usec = 0;  // device timestamp
  std::vector<Body> bodies;
};

}  // namespace sonopath::perception
