#pragma once
// The topics and frames of the two-machine link (docs/deployment.md): ROS 2 names (rt/ + the topic), so a
// ROS 2 node sees them as /sonopath/trajectory, /joint_states, /tf, ….

#include <string>
#include <vector>

namespace sonopath::dds {

inline constexpr const char* kTrajectoryTopic = "rt/sonopath/trajectory";   // sonopath_msgs/ScanTrajectory
inline constexpr const char* kProbePosesTopic = "rt/sonopath/probe_poses";  // geometry_msgs/PoseArray
inline constexpr const char* kStatusTopic = "rt/sonopath/status";           // sonopath_msgs/ControlStatus
inline constexpr const char* kJointStatesTopic = "rt/joint_states";         // sensor_msgs/JointState
inline constexpr const char* kTfTopic = "rt/tf";                            // tf2_msgs/TFMessage
inline constexpr const char* kWorldTopic = "rt/sonopath/sim/world";         // sonopath_msgs/WorldSnapshot

struct LinkNames {
  std::string base_frame = "panda_link0";          // the robot's base: frame_id of trajectories and poses
  std::string camera_frame = "depth_camera_link";  // the depth camera (the Azure Kinect driver's name)
  std::string scan_frame = "sonopath_scan";        // the scan reference frame, tf child of the base
  std::vector<std::string> joints;                 // the arm's 7 joint names, JointState order
};

}  // namespace sonopath::dds
