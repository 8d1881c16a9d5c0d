#include "sonopath/perception_io/open_recording.hpp"

#include <filesystem>

#include "directory_recording.hpp"
#include "mkv_recording.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/open_recording.hpp"

namespace sonopath::perception {

std::unique_ptr<Recording> openRecording(const std::string& path,
                                         const std::optional<std::string>& bodies_json) {
  if (std::filesystem::is_directory(path)) return std::make_unique<DirectoryRecording>(path, bodies_json);
  if (!std::filesystem::exists(path))
    throw InputError(path + ": does not exist (neither a recording directory nor a .mkv file)");
  return std::make_unique<MkvRecording>(path, bodies_json);
}

}  // namespace sonopath::perception
