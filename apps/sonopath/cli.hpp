#pragma once
// What every `sonopath` command shares: argument parsing, the errors' exit codes, the data directory.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"

namespace sonopath::apps {

// Positional arguments and --key value options; --set may repeat; `flags` are options without a value.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  std::vector<std::string> sets;

  Args(int argc, char** argv, int first, const std::vector<std::string>& known,
       const std::vector<std::string>& flags = {});
  bool has(const std::string& key) const { return options.count(key) > 0; }
  std::optional<std::string> get(const std::string& key) const;
  std::string need(const std::string& key) const;
};

long toInteger(const std::string& text, const std::string& what);
std::uint64_t toSeed(const std::string& text, const std::string& what);  // a random generator's seed
double toNumber(const std::string& text, const std::string& what);
// A run's length in seconds: at least a tenth of a second (a timeline needs cycles to draw), at most an hour
// (the 1 kHz log of an hour is 3.6 million rows; beyond, memory runs out before the run ends).
double toDuration(const std::string& text, const std::string& what);
// "a,b,c" → numbers; UsageError naming `what` unless there are exactly `count`.
std::vector<double> toNumbers(const std::string& text, std::size_t count, const std::string& what);
// 1 to 12 comma-separated times ≥ 0 s; throws UsageError naming `what`.
std::vector<double> toTimes(const std::string& text, const std::string& what);

// Data (config, calibration, robots): $SONOPATH_DATA_DIR, else the installed share/sonopath next to the
// binary, else the source tree the binary was built from.
std::string dataDir();
// The system config: --config FILE (default: the data directory's default.yaml), then every --set.
core::ConfigTree loadConfig(const Args& args);
void writeText(const std::filesystem::path& file, const std::string& text);
// --out: checked before any work (InputError naming it when empty, or when it or a folder above it is a
// file), created only once what it will hold is computed, so that a rejected run leaves nothing behind.
void checkOutputDirectory(const std::filesystem::path& dir);
void createOutputDirectory(const std::filesystem::path& dir);

// Runs a command and maps what it throws to the exit codes, in one place: a usage error prints the message
// and `usage`, exit 2; bad input, a bad config or robot description, exit 2; anything else, exit 1.
int guarded(const std::function<int()>& command, const std::function<void(std::ostream&)>& usage);

// Replaces this process with the executable `name` beside this one, passing argv[first..]; throws
// std::runtime_error when it cannot be started.
[[noreturn]] void execSibling(const std::string& name, int argc, char** argv, int first);

}  // namespace sonopath::apps
