#pragma once
// recording.yaml, a recording's settings (the keys: perception/recording_config.hpp, docs/formats.md).

#include <string>

#include "sonopath/perception/recording_config.hpp"

namespace sonopath::perception {

// Throws InputError naming the file and the key; an unknown key is an error, not ignored.
RecordingConfig readRecordingYaml(const std::string& path);
void writeRecordingYaml(const std::string& path, const RecordingConfig& config);

}  // namespace sonopath::perception
