#pragma once
// The recording containers on disk: a k4arecorder .mkv file or a directory recording (docs/formats.md).

#include <memory>
#include <optional>
#include <string>

#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

// Opens a k4arecorder .mkv file or a directory recording (docs/formats.md). `bodies_json` is the body
// tracking of the recording: frames are matched to it by device timestamp (MKV) or by order (directory,
// where it replaces the directory's body_tracking.json); an MKV without it has no skeletons. Throws
// InputError naming what is missing or wrong.
std::unique_ptr<Recording> openRecording(const std::string& path,
                                         const std::optional<std::string>& bodies_json = std::nullopt);

}  // namespace sonopath::perception
