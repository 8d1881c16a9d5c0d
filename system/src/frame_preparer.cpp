#include "sonopath/system/frame_preparer.hpp"

#include <limits>

#include "sonopath/system/probe_volume.hpp"

namespace sonopath::system {

FramePreparer::FramePreparer(SensorFaults faults, const perception::CameraIntrinsics& depth,
                             const control::ToolParams& tool, double probe_filter_margin_m)
    : faults_(std::move(faults)),
      rays_(faults_.walkers.empty() ? nullptr : std::make_unique<perception::RayTable>(depth)),
      volume_(probeVolume(tool, probe_filter_margin_m)),
      previous_capture_s_(-std::numeric_limits<double>::infinity()) {}

void FramePreparer::corrupt(perception::RecordingFrame& frame, double t_s) {
  faults_.corrupt(frame, t_s, previous_capture_s_, rays_.get());
  previous_capture_s_ = t_s;
}

void FramePreparer::placeArm(perception::RecordingFrame& frame,
                             const Eigen::Isometry3d& camera_from_tcp) const {
  frame.robot = placeVolume(volume_, camera_from_tcp);
}

}  // namespace sonopath::system
