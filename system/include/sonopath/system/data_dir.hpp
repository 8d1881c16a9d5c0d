#pragma once
// Where default.yaml, the calibration and the robot description are, for every front end (the CLI, Python):
// $SONOPATH_DATA_DIR when set; else <prefix>/share/sonopath when it holds config/default.yaml (an installed
// tree, `prefix` being where the caller was installed); else `source_tree`, the data/ the build came from.

#include <filesystem>
#include <string>

namespace sonopath::system {

std::string findDataDir(const std::filesystem::path& prefix, const std::string& source_tree);

}  // namespace sonopath::system
