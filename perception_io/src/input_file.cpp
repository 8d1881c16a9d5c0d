#include "sonopath/perception_io/input_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "sonopath/core/error.hpp"

namespace sonopath::perception {

std::string readInputFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError(path + ": cannot open " + what + " (no such file)");
  if (std::filesystem::is_directory(status))
    throw InputError(path + ": cannot open " + what + " (it is a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + what + " (not readable)");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read " + what);
  return text;
}

}  // namespace sonopath::perception
