#include "cli.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/output_file.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& known,
           const std::vector<std::string>& flags) {
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0) {
      positional.push_back(a);
      continue;
    }
    const std::string key = a.substr(2);
    if (std::find(flags.begin(), flags.end(), key) != flags.end()) {
      options[key] = "";
      continue;
    }
    if (std::find(known.begin(), known.end(), key) == known.end()) throw UsageError("unknown option " + a);
    if (i + 1 >= argc) throw UsageError("option " + a + " needs a value");
    if (key == "set")
      sets.push_back(argv[++i]);
    else
      options[key] = argv[++i];
  }
}

std::optional<std::string> Args::get(const std::string& key) const {
  const auto it = options.find(key);
  return it == options.end() ? std::nullopt : std::optional<std::string>(it->second);
}

std::string Args::need(const std::string& key) const {
  if (auto v = get(key)) return *v;
  throw UsageError("missing --" + key);
}

long toInteger(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    const long v = std::stol(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(what + " must be a whole number, got '" + text + "'");
}

std::uint64_t toSeed(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    if (!text.empty() && std::isdigit(static_cast<unsigned char>(text[0]))) {
      const unsigned long long v = std::stoull(text, &used);
      if (used == text.size()) return v;
    }
  } catch (const std::exception&) {
  }
  throw UsageError(what + " must be a whole number in [0, 2^64), got '" + text + "'");
}

double toNumber(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(what + " must be a finite number, got '" + text + "'");
}

double toDuration(const std::string& text, const std::string& what) {
  constexpr double kMinS = 0.1, kMaxS = 3600.0;
  const double s = toNumber(text, what);
  if (!(s >= kMinS && s <= kMaxS))
    throw UsageError(what + " must be between 0.1 and 3600 s, got '" + text + "'");
  return s;
}

namespace {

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
  if (const char* env = std::getenv("SONOPATH_DATA_DIR")) return env;
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "sonopath";
    if (fs::exists(installed / "config" / "default.yaml")) return installed.string();
  }
  return SONOPATH_DATA_DIR;
}

core::ConfigTree loadConfig(const Args& args) {
  const std::string defaults = dataDir() + "/config/default.yaml";
  auto tree = core::ConfigTree::fromFile(args.get("config").value_or(defaults));
  for (const auto& s : args.sets) tree.applyOverride(s);
  // default.yaml names every key there is: a key it lacks is a typo, not a silently ignored setting.
  tree.checkKeysAgainst(core::ConfigTree::fromFile(defaults));
  return tree;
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

int guarded(const std::function<int()>& command, const std::function<void(std::ostream&)>& usage) {
  try {
    return command();
  } catch (const UsageError& e) {
    std::cerr << "sonopath: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  } catch (const Error& e) {
    std::cerr << "sonopath: " << e.kind() << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sonopath: internal error: " << e.what() << '\n';
    return 1;
  }
}

void execSibling(const std::string& name, int argc, char** argv, int first) {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable's directory: " + ec.message());
  const std::string path = (exe.parent_path() / name).string();
  std::vector<char*> args{const_cast<char*>(path.c_str())};
  for (int i = first; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(path.c_str(), args.data());
  throw std::runtime_error("cannot start " + path + ": " + std::strerror(errno));
}

}  // namespace sonopath::apps
