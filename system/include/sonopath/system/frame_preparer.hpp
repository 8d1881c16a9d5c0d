#pragma once
// What both loops — the simulator's closed loop and the live runtime — do with a camera frame around
// perception: the sensor faults due at its capture time, the arm's probe cut out by the self-filter, and when
// a stalled perception delivers its result.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "sonopath/control/robot_description.hpp"
#include "sonopath/perception/camera_intrinsics.hpp"
#include "sonopath/perception/exclusion_capsule.hpp"
#include "sonopath/perception/ray_table.hpp"
#include "sonopath/system/sensor_faults.hpp"

namespace sonopath::system {

class FramePreparer {
 public:
  FramePreparer(SensorFaults faults, const perception::CameraIntrinsics& depth,
                const control::ToolParams& tool, double probe_filter_margin_m);

  // False while the camera is dark at t_s: nothing is captured.
  bool cameraLive(double t_s) const { return !faults_.cameraDark(t_s); }
  // The faults due in the frame captured at t_s; call for every capture, in time order, on one thread.
  void corrupt(perception::RecordingFrame& frame, double t_s);
  // The arm's probe volume, placed at the TCP (camera frame), for the self-filter.
  void placeArm(perception::RecordingFrame& frame, const Eigen::Isometry3d& camera_from_tcp) const;
  // When a result due at `due_s` may reach the controller (a stall holds it to the stall's end).
  double deliveredAt(double due_s) const { return faults_.deliveredAt(due_s); }

 private:
  SensorFaults faults_;
  std::unique_ptr<perception::RayTable> rays_;  // only when someone walks through the view
  std::vector<perception::ExclusionCapsule> volume_;
  double previous_capture_s_;
};

}  // namespace sonopath::system
