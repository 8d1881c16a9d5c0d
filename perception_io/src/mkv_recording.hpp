#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

// A k4arecorder Matroska file read through libavformat: tracks found by their title tags (DEPTH, COLOR), the
// depth mode from K4A_DEPTH_MODE, the calibration from the calibration.json attachment, device timestamps
// from the block timecodes + K4A_START_OFFSET_NS; artery side, patient and camera → base from REC.yaml beside
// REC.mkv if there is one (recording.yaml's format; its depth_mode gives way to the file's tag). Opening
// reads the file once to index the depth frames; frame() then seeks. Not safe to use from two threads at
// once.
class MkvRecording final : public Recording {
 public:
  MkvRecording(const std::string& file, const std::optional<std::string>& bodies_json);
  ~MkvRecording() override;

  const std::string& path() const override { return file_; }
  int frameCount() const override { return static_cast<int>(captures_.size()); }
  const DeviceCalibration& calibration() const override { return calibration_; }
  const RecordingConfig& config() const override { return config_; }
  RecordingFrame frame(int index) const override;
  const std::optional<ColourStream>& colourStream() const override { return colour_; }
  cv::Mat colourImage(int index) const override;

 private:
  struct Demuxer;
  struct Capture {
    std::int64_t depth_pts = 0;              // depth block timecode, stream time base
    std::int64_t timestamp_usec = 0;         // device timestamp
    std::optional<std::int64_t> colour_pts;  // the colour image of the same capture
    std::vector<Body> bodies;
  };

  void index(std::int64_t start_offset_usec);
  void matchBodies(const std::string& bodies_json);
  // The packet of `stream` with timecode `pts`, read after seeking to it.
  std::vector<std::uint8_t> readPacket(int stream, std::int64_t pts) const;

  std::string file_;
  std::unique_ptr<Demuxer> demux_;
  DeviceCalibration calibration_;
  RecordingConfig config_;
  std::optional<ColourStream> colour_;
  int depth_stream_ = -1, colour_stream_ = -1;
  std::vector<Capture> captures_;
};

}  // namespace sonopath::perception
