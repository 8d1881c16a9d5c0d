#pragma once
// A small valid directory recording written to a fresh temporary folder, for tests to break one piece at a
// time.

#include <filesystem>
#include <string>

namespace sonopath::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// calibration.json (the real one), body_tracking.json with `frames` frames of one body, depth/*.png 640×576.
void writeMinimalRecording(const std::filesystem::path& dir, int frames = 2);
void writeText(const std::filesystem::path& file, const std::string& text);
std::string readText(const std::filesystem::path& file);

}  // namespace sonopath::test
