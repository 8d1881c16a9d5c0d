#pragma once
// Writes a Matroska file laid out as k4arecorder writes one (DEPTH track b16g with K4A_DEPTH_MODE, the
// calibration.json attachment, K4A_START_OFFSET_NS, block timecodes = device time − offset), through FFmpeg's
// muxer: multi-frame recordings for the reader's tests, which the one real file (a single capture) cannot be.
// Unlike k4arecorder (µs), FFmpeg's muxer writes block timecodes in ms: timestamps come back rounded to 1 ms.

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace sonopath::test {

struct K4aMkvContent {
  std::vector<cv::Mat> depth_mm;              // CV_16UC1, all the same size
  std::vector<std::int64_t> timestamps_usec;  // device timestamps, increasing; the first is the start offset
  std::string depth_mode = "NFOV_UNBINNED";
  std::string calibration_json;
  // Optional COLOR track: one JPEG per capture, empty where that capture has no colour image; its
  // K4A_COLOR_MODE tag says colour_mode (another mode than MJPG_720P makes a file the reader must refuse).
  std::vector<std::vector<std::uint8_t>> colour_jpeg;
  std::string colour_mode = "MJPG_720P";
};

// Throws std::runtime_error when FFmpeg refuses.
void writeK4aMkv(const std::string& path, const K4aMkvContent& content);

}  // namespace sonopath::test
