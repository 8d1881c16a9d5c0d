#pragma once
// A recorded session, whatever its container or source: frames of depth (or point clouds) with their
// skeletons. The containers on disk are perception_io's (open_recording.hpp).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/perception/body.hpp"
#include "sonopath/perception/colour_mode.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/exclusion_capsule.hpp"
#include "sonopath/perception/recording_config.hpp"

namespace sonopath::perception {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using NormalCloud = pcl::PointCloud<pcl::PointNormal>;  // points with surface normals

struct RecordingFrame {
  int index = 0;
  std::int64_t timestamp_usec = 0;  // device timestamp
  std::vector<Body> bodies;
  cv::Mat depth_mm;                     // CV_16UC1 in mm, 0 = invalid; empty for point-cloud recordings
  Cloud::Ptr cloud_m;                   // point-cloud recordings only: metres, depth-camera frame
  std::vector<ExclusionCapsule> robot;  // live and simulated frames: the probe's volume at capture
};

// A recording's colour camera: its mode, its intrinsics in that mode and where it sits relative to depth.
struct ColourStream {
  ColourMode mode;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d colour_from_depth = Eigen::Isometry3d::Identity();  // metres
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
  // The colour camera, when the recording has a colour track.
  virtual const std::optional<ColourStream>& colourStream() const = 0;
  // The colour image (8-bit BGR) of frame `index`'s capture; empty when that capture has none (the camera
  // drops colour frames now and then). Throws InputError when the recording has no colour track or the image
  // does not decode.
  virtual cv::Mat colourImage(int index) const = 0;

  CameraIntrinsics depthIntrinsics() const { return calibration().depthIntrinsics(config().depth_mode); }
};

}  // namespace sonopath::perception
