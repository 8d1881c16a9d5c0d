#include "cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>

#include "sonopath/perception_io/output_file.hpp"
#include "sonopath/system/data_dir.hpp"
#include "sonopath/system/system_config.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

void ConfigOptions::addTo(CLI::App& app) {
  app.add_option("--config", file, "the config file (default: the data directory's config/default.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", sets,
                 "override one config key, as key=value (repeatable; `sonopath config --schema`)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

core::ConfigTree ConfigOptions::load() const {
  return system::loadSystemConfig(dataDir(), file.empty() ? std::nullopt : std::optional(file), sets);
}

system::SystemConfig ConfigOptions::system() const {
  return system::SystemConfig::fromConfig(load());
}

CLI::Validator finiteIn(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  return CLI::Validator(
      [lo, hi, range = range.str()](std::string& text) -> std::string {
        double v = 0;
        if (CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v >= lo && v <= hi) return "";
        return "'" + text + "' is not a number in " + range;
      },
      "NUMBER in " + range.str());
}

CLI::Validator seedValue() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, v);
        if (!text.empty() && error == std::errc() && stop == end) return "";
        return "'" + text + "' is not a whole number in [0, 18446744073709551615]";
      },
      "SEED in [0, 2^64)");
}

CLI::Option* addDurationOption(CLI::App& app, std::optional<double>& duration_s,
                               const std::string& description) {
  return app.add_option("--duration", duration_s, description)->check(finiteIn(0.1, 3600.0));
}

namespace {

double toNumber(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(what + " must be a finite number, got '" + text + "'");
}

// The comma-separated numbers of `text`; an empty item (a trailing comma too) leaves the result short.
std::vector<double> splitNumbers(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) v.push_back(toNumber(item, what));
  if (!text.empty() && text.back() == ',') v.clear();
  return v;
}

}  // namespace

std::vector<double> toNumbers(const std::string& text, std::size_t count, const std::string& what) {
  const std::vector<double> v = splitNumbers(text, what);
  if (v.size() != count)
    throw UsageError(what + " needs " + std::to_string(count) + " comma-separated numbers, got '" + text +
                     "'");
  return v;
}

std::vector<double> toTimes(const std::string& text, const std::string& what) {
  constexpr std::size_t kMaxTimes = 12;
  const std::vector<double> v = splitNumbers(text, what);
  if (v.empty() || v.size() > kMaxTimes || std::any_of(v.begin(), v.end(), [](double t) { return t < 0.0; }))
    throw UsageError(what + " needs 1 to " + std::to_string(kMaxTimes) +
                     " comma-separated times ≥ 0 s, got '" + text + "'");
  return v;
}

std::string dataDir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);  // <prefix>/bin/sonopath
  return system::findDataDir(ec ? fs::path() : exe.parent_path().parent_path(), SONOPATH_DATA_DIR);
}

std::string defaultCalibration() {
  return dataDir() + "/calibration/azure-kinect-calibration-001514394512.json";
}

void writeText(const fs::path& file, const std::string& text) {
  perception::writeOutputFile(file.string(), text + "\n", "file");
}

void checkOutputDirectory(const fs::path& dir) {
  if (dir.empty()) throw UsageError("--out must name a directory, got ''");
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    std::error_code ec;
    const auto status = fs::status(p, ec);
    if (fs::exists(status)) {
      if (!fs::is_directory(status))
        throw InputError(dir.string() + ": cannot be the output directory: " + p.string() + " is a file");
      return;
    }
    if (p == p.parent_path()) return;
  }
}

void createOutputDirectory(const fs::path& dir) {
  checkOutputDirectory(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the output directory (" + ec.message() + ")");
}

int runCommandLine(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv) {
  const auto chosen = [&]() -> const Command* {
    for (const auto& c : commands)
      if (c.app->parsed()) return &c;
    return nullptr;
  };
  const auto helpHint = [&] {
    const Command* c = chosen();
    return "see `" + (c ? c->app->get_parent()->get_name() + " " + c->app->get_name() : app.get_name()) +
           " --help`";
  };
  try {
    // CLI11 would only say that a subcommand is required.
    if (argc > 1 && argv[1][0] != '-' &&
        std::none_of(commands.begin(), commands.end(),
                     [&](const Command& c) { return c.app->get_name() == argv[1]; })) {
      std::string names;
      for (const auto& c : commands) names += (names.empty() ? "" : ", ") + c.app->get_name();
      throw UsageError("unknown command '" + std::string(argv[1]) + "' (the commands: " + names + ")");
    }
    app.parse(argc, argv);
    return chosen()->run();
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as "errors" with exit code 0; every other one is a usage error.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::cerr << app.get_name() << ": " << e.what() << " (" << helpHint() << ")\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << app.get_name() << ": " << e.what() << " (" << helpHint() << ")\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << app.get_name() << ": " << e.kind() << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": internal error: " << e.what() << '\n';
    return 1;
  }
}

void execSibling(const std::string& name, const std::vector<std::string>& args) {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable's directory: " + ec.message());
  const std::string path = (exe.parent_path() / name).string();
  std::vector<char*> argv{const_cast<char*>(path.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(path.c_str(), argv.data());
  throw std::runtime_error("cannot start " + path + ": " + std::strerror(errno));
}

}  // namespace sonopath::apps
