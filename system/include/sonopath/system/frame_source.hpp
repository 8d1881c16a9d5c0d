#pragma once
// A camera as the live runtime meets it: frames on the camera thread, each when the camera delivers it — a
// recording released at its timestamps, the simulator's virtual Kinect, a driver's stream — with what
// perception must know of the camera. The runtime applies the fault windows and hands the frames on.

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>

#include "sonopath/perception/camera_intrinsics.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::system {

struct CapturedFrame {
  perception::RecordingFrame frame;
  double robot_time_s = 0.0;             // the controller's clock at capture
  std::int64_t capture_ns = 0;           // CLOCK_MONOTONIC at capture (at release, for a recording)
  std::int64_t capture_realtime_ns = 0;  // the same instant on CLOCK_REALTIME: the stamp across machines
  double camera_ms = 0.0;                // rendering or decoding before release
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Waits until the next frame is due and fills `out`; false once the source has no more frames or `stop`
  // is set (then `out` is unspecified). Throws InputError when the source fails.
  virtual bool next(CapturedFrame& out, const std::atomic<bool>& stop) = 0;
  virtual const perception::CameraIntrinsics& depthIntrinsics() const = 0;
  virtual const perception::RecordingConfig& recordingConfig() const = 0;
  virtual Eigen::Isometry3d baseFromCamera() const = 0;
};

}  // namespace sonopath::system
