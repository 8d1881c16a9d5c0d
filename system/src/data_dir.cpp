#include "sonopath/system/data_dir.hpp"

#include <cstdlib>
#include <system_error>

namespace sonopath::system {

std::string findDataDir(const std::filesystem::path& prefix, const std::string& source_tree) {
  if (const char* env = std::getenv("SONOPATH_DATA_DIR")) return env;
  const auto installed = prefix / "share" / "sonopath";
  std::error_code ec;
  if (!prefix.empty() && std::filesystem::is_regular_file(installed / "config" / "default.yaml", ec))
    return installed.string();
  return source_tree;
}

}  // namespace sonopath::system
