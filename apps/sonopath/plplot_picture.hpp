#pragma once
// A PLplot picture written as every output file is (perception_io/output_file.hpp: a temporary name, renamed
// at the end). `draw(file)` opens its own plstream on `file` and closes it. PLplot exits the process when it
// cannot open its file, so the folder is checked first; it reports no error of its own, so the file's
// existence is its success.

#include <filesystem>
#include <functional>
#include <string>

#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/output_file.hpp"

namespace sonopath::apps {

inline void writePlplotPicture(const std::string& path, const std::function<void(const std::string&)>& draw) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(path + ": the directory does not exist");
  perception::writeOutputFile(path, "picture", [&](const std::string& file) {
    draw(file);
    return std::filesystem::exists(file);
  });
}

}  // namespace sonopath::apps
