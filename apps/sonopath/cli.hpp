#pragma once
// What every `sonopath` command shares: the command line (CLI11), the options that load the config, the exit
// codes, the data directory and the output directory's checks.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/system/system_config.hpp"

namespace sonopath::apps {

// One command: its CLI11 subcommand, with its options bound to the state that `run` reads once the command
// line is parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// --config FILE and --set key=value (repeatable): the system config a command runs on.
struct ConfigOptions {
  std::string file;  // empty: the data directory's default.yaml
  std::vector<std::string> sets;

  void addTo(CLI::App& app);
  core::ConfigTree load() const;  // every key checked against the schema; throws ConfigError
  // The same, read once into its typed sections: what a command passes down.
  system::SystemConfig system() const;
};

// A number in [lo, hi]; unlike CLI::Range, NaN is refused.
CLI::Validator finiteIn(double lo, double hi);
// A whole number in [0, 2^64), in decimal digits; CLI11's own conversion wraps "-1" round to 2^64 − 1 and
// saturates a longer number at 2^64 − 1 without a word.
CLI::Validator seedValue();
// A seed (std::uint64_t, or std::optional of one) checked by seedValue().
template <class Seed>
CLI::Option* addSeedOption(CLI::App& app, const std::string& name, Seed& seed,
                           const std::string& description) {
  auto* option = app.add_option(name, seed, description)->check(seedValue());
  if constexpr (std::is_same_v<Seed, std::uint64_t>) option->capture_default_str();
  return option;
}
// A run's length in seconds: at least a tenth of a second (a timeline needs cycles to draw), at most an hour
// (the 1 kHz log of an hour is 3.6 million rows; beyond, memory runs out before the run ends).
CLI::Option* addDurationOption(CLI::App& app, std::optional<double>& duration_s,
                               const std::string& description);

// "a,b,c" → numbers; UsageError naming `what` unless there are exactly `count` finite ones.
std::vector<double> toNumbers(const std::string& text, std::size_t count, const std::string& what);
// 1 to 12 comma-separated times ≥ 0 s; throws UsageError naming `what`.
std::vector<double> toTimes(const std::string& text, const std::string& what);

// Data (config, calibration, robots): $SONOPATH_DATA_DIR, else the installed share/sonopath next to the
// binary, else the source tree the binary was built from.
std::string dataDir();
// The Azure Kinect factory calibration in the data directory (docs/sources.md): the virtual Kinect's lens.
std::string defaultCalibration();
void writeText(const std::filesystem::path& file, const std::string& text);
// --out: checked before any work (UsageError when empty, InputError when it or a folder above it is a
// file), created only once what it will hold is computed, so that a rejected run leaves nothing behind.
void checkOutputDirectory(const std::filesystem::path& dir);
void createOutputDirectory(const std::filesystem::path& dir);

// Parses the command line with `app` and runs the command it names, mapping every outcome to the exit code
// in one place: --help and --version 0; a usage error (CLI11's, or a UsageError from a command's own checks:
// the message, naming the option, and where the command's help is) 2; bad input, a bad config or robot
// description 2; anything else 1.
int runCommandLine(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv);

// Replaces this process with the executable `name` beside this one, passing `args`; throws
// std::runtime_error when it cannot be started.
[[noreturn]] void execSibling(const std::string& name, const std::vector<std::string>& args);

}  // namespace sonopath::apps
