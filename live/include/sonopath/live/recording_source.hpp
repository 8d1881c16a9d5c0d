#pragma once
// A recording as a live camera: each frame decoded ahead and released at its timestamp (never faster),
// stamped with the robot's clock as `robot_time_s` reads it (the backend's, in one process). Recordings of a
// real camera carry no arm: the stand-in arm (system::KinematicBackend) follows the reference instead.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include <functional>

#include "sonopath/perception/recording.hpp"
#include "sonopath/system/frame_source.hpp"

namespace sonopath::live {

class RecordingSource : public system::FrameSource {
 public:
  // `base_from_camera`: where the camera stood, used when the recording does not say (RecordingConfig).
  RecordingSource(std::unique_ptr<perception::Recording> recording, std::function<double()> robot_time_s,
                  const Eigen::Isometry3d& base_from_camera);

  bool next(system::CapturedFrame& out, const std::atomic<bool>& stop) override;
  const perception::CameraIntrinsics& depthIntrinsics() const override { return intrinsics_; }
  const perception::RecordingConfig& recordingConfig() const override { return recording_->config(); }
  Eigen::Isometry3d baseFromCamera() const override { return base_from_camera_; }

  // From the first frame's timestamp to the last's.
  double lengthS() const;

 private:
  std::unique_ptr<perception::Recording> recording_;
  std::function<double()> robot_time_s_;
  perception::CameraIntrinsics intrinsics_;
  Eigen::Isometry3d base_from_camera_;
  int index_ = 0;
  std::int64_t start_ns_ = 0, first_usec_ = 0;
};

}  // namespace sonopath::live
