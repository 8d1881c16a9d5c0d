#pragma once
// A recording's settings (recording.yaml, read and written by perception_io's recording_yaml.hpp). In the
// file every key is optional:
//   depth_mode: NFOV_UNBINNED | NFOV_2X2BINNED | WFOV_2X2BINNED | WFOV_UNBINNED   (default NFOV_UNBINNED)
//   artery_side: left | right                 (the patient's side to scan; default right)
//   patient_body_id: N                        (default: chosen by the scene, see PatientSelector)
//   camera_to_base: {rotation: [9, row-major], translation: [3, m]}   (read into base_from_camera)

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "sonopath/perception/depth_mode.hpp"

namespace sonopath::perception {

enum class ArterySide { kLeft, kRight };

struct RecordingConfig {
  DepthMode depth_mode = DepthMode::kNfovUnbinned;
  ArterySide artery_side = ArterySide::kRight;
  std::optional<int> patient_body_id;
  std::optional<Eigen::Isometry3d> base_from_camera;
};

std::string toString(ArterySide side);

}  // namespace sonopath::perception
