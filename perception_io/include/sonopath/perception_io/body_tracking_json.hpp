#pragma once
// The Body Tracking SDK offline_processor JSON: {"frames":[{"bodies":[{"body_id","joint_positions"
// (32×[x,y,z] mm)}],"frame_id","num_bodies","timestamp_usec"}],"joint_names",...}. Orientations are accepted
// and ignored.

#include <string>
#include <vector>

#include "sonopath/perception/body.hpp"

namespace sonopath::perception {

// Throws InputError naming the file and the field (frame index, body, joint) that is wrong.
std::vector<BodyFrame> readBodyTrackingJson(const std::string& path);

void writeBodyTrackingJson(const std::string& path, const std::vector<BodyFrame>& frames,
                           const std::string& source_file);

}  // namespace sonopath::perception
