#pragma once
// The Azure Kinect ROS 2 driver as a camera (`perceive --source ros2`): depth/image_raw (sensor_msgs/Image,
// 16UC1 millimetres, not undistorted), depth/camera_info (its rational_polynomial model unprojects) and
// body_tracking_data (visualization_msgs/MarkerArray, Humble's: a marker per joint of every body, id =
// body × 100 + joint in the Body Tracking SDK's order, positions in metres in the depth camera frame) —
// the driver's usage notes and its device source (microsoft/Azure_Kinect_ROS_Driver, humble). An image and
// the markers with its stamp make one frame; an image whose markers have not come 0.5 s later goes on
// without skeletons (perception then sees no patient). Readers are best effort, so they match the driver's
// writers whatever their reliability.

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>

#include "sonopath/dds/domain.hpp"
#include "sonopath/perception/recording_config.hpp"
#include "sonopath/system/frame_source.hpp"

namespace sonopath::dds {

struct DriverSourceOptions {
  std::string topic_prefix = "rt/";  // rt/ + the driver's namespace, e.g. "rt/k4a/"
  // Artery side, patient id, and camera → base when known; the depth mode comes from the image size.
  perception::RecordingConfig recording;
  double wait_for_driver_s = 10.0;  // for the first camera_info
  double markers_wait_s = 0.5;
  std::function<double()> robot_time_s;  // the frames' clock
};

struct DriverCounts {
  long images = 0, marker_arrays = 0, camera_infos = 0;
  long frames = 0, frames_without_bodies = 0;
  long rejected_images = 0;  // a wrong encoding or size, or no camera_info of that size
};

class DriverSource : public system::FrameSource {
 public:
  // Waits for the driver's camera_info; throws InputError naming the topic and domain when it does not come.
  DriverSource(const Domain& domain, const DriverSourceOptions& options);
  ~DriverSource() override;
  DriverSource(const DriverSource&) = delete;
  DriverSource& operator=(const DriverSource&) = delete;

  bool next(system::CapturedFrame& out, const std::atomic<bool>& stop) override;
  const perception::CameraIntrinsics& depthIntrinsics() const override;
  const perception::RecordingConfig& recordingConfig() const override;
  Eigen::Isometry3d baseFromCamera() const override;
  // Where the camera stands when the recording config does not say (before the run starts).
  void setDefaultBaseFromCamera(const Eigen::Isometry3d& base_from_camera);
  DriverCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonopath::dds
