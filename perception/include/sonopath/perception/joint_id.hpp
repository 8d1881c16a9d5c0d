#pragma once
// The Azure Kinect Body Tracking SDK's 32 joints, in enum order (k4abt_joint_id_t).

#include <array>
#include <optional>
#include <string_view>

namespace sonopath::perception {

enum class JointId : int {
  kPelvis = 0,
  kSpineNavel,
  kSpineChest,
  kNeck,
  kClavicleLeft,
  kShoulderLeft,
  kElbowLeft,
  kWristLeft,
  kHandLeft,
  kHandtipLeft,
  kThumbLeft,
  kClavicleRight,
  kShoulderRight,
  kElbowRight,
  kWristRight,
  kHandRight,
  kHandtipRight,
  kThumbRight,
  kHipLeft,
  kKneeLeft,
  kAnkleLeft,
  kFootLeft,
  kHipRight,
  kKneeRight,
  kAnkleRight,
  kFootRight,
  kHead,
  kNose,
  kEyeLeft,
  kEarLeft,
  kEyeRight,
  kEarRight,
};

inline constexpr int kJointCount = 32;

// Names as the offline_processor writes them in "joint_names".
inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "PELVIS",         "SPINE_NAVEL", "SPINE_CHEST", "NECK",         "CLAVICLE_LEFT", "SHOULDER_LEFT",
    "ELBOW_LEFT",     "WRIST_LEFT",  "HAND_LEFT",   "HANDTIP_LEFT", "THUMB_LEFT",    "CLAVICLE_RIGHT",
    "SHOULDER_RIGHT", "ELBOW_RIGHT", "WRIST_RIGHT", "HAND_RIGHT",   "HANDTIP_RIGHT", "THUMB_RIGHT",
    "HIP_LEFT",       "KNEE_LEFT",   "ANKLE_LEFT",  "FOOT_LEFT",    "HIP_RIGHT",     "KNEE_RIGHT",
    "ANKLE_RIGHT",    "FOOT_RIGHT",  "HEAD",        "NOSE",         "EYE_LEFT",      "EAR_LEFT",
    "EYE_RIGHT",      "EAR_RIGHT"};

// Parent of each joint (-1 for the root), for drawing bones.
inline constexpr std::array<int, kJointCount> kJointParents = {-1, 0,  1,  2,  2,  4,  5,  6,  7,  8,  7,
                                                               2,  11, 12, 13, 14, 15, 14, 0,  18, 19, 20,
                                                               0,  22, 23, 24, 3,  26, 26, 26, 26, 26};

// The joints a_h uses: where a hand can grab the probe.
inline constexpr std::array<JointId, 6> kHandJoints = {JointId::kHandLeft,     JointId::kHandtipLeft,
                                                       JointId::kThumbLeft,    JointId::kHandRight,
                                                       JointId::kHandtipRight, JointId::kThumbRight};

constexpr int index(JointId j) {
  return static_cast<int>(j);
}
constexpr std::string_view jointName(JointId j) {
  return kJointNames[static_cast<std::size_t>(j)];
}

}  // namespace sonopath::perception
