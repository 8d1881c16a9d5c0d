#pragma once
// A recorded session, whatever its container: frames of depth (or point clouds) with their skeletons.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "sonopath/perception/body.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/recording_config.hpp"

namespace sonopath::perception {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

struct RecordingFrame {
  int index = 0;
  std::int64_t timestamp_usec = 0;
  std::vector<Body> bodies;
  cv::Mat depth_mm;    // CV_16UC1 in mm, 0 = invalid; empty for point-cloud recordings
  Cloud::Ptr cloud_m;  // point-cloud recordings only: metres, depth-camera frame
};

class Recording {
 public:
  virtual ~Recording() = default;
  virtual const std::string& path() const = 0;
  virtual int frameCount() const = 0;
  virtual const DeviceCalibration& calibration() const = 0;
  virtual const RecordingConfig& config() const = 0;
  // Throws InputError when the frame's data is unreadable or inconsistent.
  virtual RecordingFrame frame(int index) const = 0;

  CameraIntrinsics depthIntrinsics() const { return calibration().depthIntrinsics(config().depth_mode); }
};

// Opens a directory recording (docs/formats.md). Throws InputError naming what is missing or wrong.
std::unique_ptr<Recording> openRecording(const std::string& path);

}  // namespace sonopath::perception
