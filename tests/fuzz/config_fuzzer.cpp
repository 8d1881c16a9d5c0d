// libFuzzer target over the system config: the input is a YAML document, then (after a NUL byte) `--set`
// overrides, one per line; its keys are checked against the schema and every section read, as `sonopath
// config --dump` does. ConfigError is the one accepted outcome (the CLI's exit 2); anything else that
// escapes, a crash or a sanitizer report, is a finding.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/system/system_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sonopath;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  try {
    auto tree = core::ConfigTree::fromString(input.substr(0, nul), "fuzz.yaml");
    if (nul != std::string::npos) {
      std::istringstream lines(input.substr(nul + 1));
      for (std::string line; std::getline(lines, line);) tree.applyOverride(line);
    }
    system::checkSystemConfigKeys(tree);
    (void)system::SystemConfig::fromConfig(tree);
  } catch (const ConfigError&) {
  }
  return 0;
}
