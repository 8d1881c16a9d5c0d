#include "sonopath/perception_io/output_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "sonopath/core/error.hpp"

namespace fs = std::filesystem;

namespace sonopath::perception {

namespace {

bool writeAll(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  return !out.fail();
}

}  // namespace

void writeOutputFile(const std::string& path, const std::string& what,
                     const std::function<bool(const std::string&)>& write) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::is_directory(status)) throw InputError(path + ": cannot write " + what + " (it is a directory)");
  const fs::path target(path);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    // A device: the writer's file goes to the temporary folder and is copied over with checked writes,
    // since some writers (PCL's) do not check their own.
    const fs::path staged = fs::temp_directory_path() /
                            (".part-" + std::to_string(::getpid()) + "-" + target.filename().string());
    const bool staged_ok = write(staged.string());
    std::ifstream in(staged, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    fs::remove(staged, ec);
    if (!staged_ok || !writeAll(path, bytes)) throw InputError(path + ": cannot write " + what);
    return;
  }
  const std::string part = (target.parent_path() / (".part-" + target.filename().string())).string();
  if (!write(part)) {
    fs::remove(part, ec);
    throw InputError(path + ": cannot write " + what);
  }
  fs::rename(part, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(part, ec);
    throw InputError(path + ": cannot write " + what + " (" + why + ")");
  }
}

void writeOutputFile(const std::string& path, const std::string& text, const std::string& what) {
  writeOutputFile(path, what, [&](const std::string& p) { return writeAll(p, text); });
}

}  // namespace sonopath::perception
