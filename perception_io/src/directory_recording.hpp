#pragma once

#include <string>
#include <vector>

#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

// calibration.json + body_tracking.json + depth/*.png (or clouds/*.pcd|*.ply) + optional recording.yaml.
// The sorted file list is the frame order (FFmpeg numbers from 1 unless told otherwise). No colour.
class DirectoryRecording final : public Recording {
 public:
  // `bodies_json` replaces the directory's body_tracking.json.
  DirectoryRecording(const std::string& dir, const std::optional<std::string>& bodies_json);

  const std::string& path() const override { return dir_; }
  int frameCount() const override { return static_cast<int>(bodies_.size()); }
  const DeviceCalibration& calibration() const override { return calibration_; }
  const RecordingConfig& config() const override { return config_; }
  RecordingFrame frame(int index) const override;
  const std::optional<ColourStream>& colourStream() const override { return no_colour_; }
  cv::Mat colourImage(int index) const override;

 private:
  cv::Mat readDepth(const std::string& file) const;
  Cloud::Ptr readCloud(const std::string& file) const;

  std::string dir_;
  DeviceCalibration calibration_;
  RecordingConfig config_;
  std::vector<BodyFrame> bodies_;
  std::vector<std::string> files_;  // one per frame
  bool clouds_ = false;
  std::optional<ColourStream> no_colour_;
};

}  // namespace sonopath::perception
