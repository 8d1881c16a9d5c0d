#pragma once

#include <Eigen/Core>

namespace sonopath::sim {

// The scripted state of the people in the clinic scene at one instant (world frame: z up, the patient sits
// at the origin facing +x, the patient's left is +y).
struct PeoplePose {
  bool patient_present = true;
  Eigen::Vector3d patient_offset_m = Eigen::Vector3d::Zero();  // whole-body sway
  double lean_forward_rad = 0;                                 // at the pelvis
  double lean_side_rad = 0;                                    // at the pelvis, + toward the patient's left
  double neck_tilt_rad = 0;                                    // forward tilt at the neck base
  double head_yaw_rad = 0;                                     // head turn, + toward the patient's left
  double head_nod_rad = 0;
  bool doctor_present = true;
  // The doctor's right hand in the world frame (the rest of the doctor stands still at the patient's left).
  Eigen::Vector3d doctor_hand_m = Eigen::Vector3d(0.25, 0.45, 1.05);
};

}  // namespace sonopath::sim
