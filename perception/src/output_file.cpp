#include "sonopath/perception/output_file.hpp"

#include <filesystem>
#include <fstream>

#include "sonopath/perception/input_error.hpp"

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

void writeOutputFile(const std::string& path, const std::string& text, const std::string& what) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::is_directory(status)) throw InputError(path + ": cannot write " + what + " (it is a directory)");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (!writeAll(path, text)) throw InputError(path + ": cannot write " + what);
    return;
  }
  const std::string part = path + ".part";
  if (!writeAll(part, text)) {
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

}  // namespace sonopath::perception
