#pragma once
// trajectory.json (docs/formats.md): {"units":"m","frame":"depth_camera","frames":[{"index","timestamp_usec",
// "valid","reason","scan_frame":{"origin","rotation" (row-major, columns x,y,z)},"skin_points","normals",
// "poses":[{"position","quaternion" [w,x,y,z]}]}]}. Stable: other tools read it.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "sonopath/core/scan_trajectory.hpp"

namespace sonopath::perception {

void writeTrajectoryJson(const std::string& path, const std::vector<core::ScanTrajectory>& frames);
std::vector<core::ScanTrajectory> readTrajectoryJson(const std::string& path);  // throws InputError

// One element of "frames", for formats that embed it (ground_truth.json). Reading throws InputError naming
// `path` and the field.
nlohmann::json trajectoryFrameToJson(const core::ScanTrajectory& frame);
core::ScanTrajectory trajectoryFrameFromJson(const nlohmann::json& frame, const std::string& path);

}  // namespace sonopath::perception
