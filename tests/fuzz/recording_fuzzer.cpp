// libFuzzer target over one file of a recording (SONOPATH_FUZZ_FILE: calibration.json, recording.yaml,
// body_tracking.json, depth/000000.png, clouds/000000.pcd, clouds/000000.ply, recording.mkv or
// trajectory.json), read through the same entry point as the CLI: the input replaces that file in an
// otherwise valid one-frame recording (built once from the seed corpus's template), then the recording is
// opened and every frame read. The readers may reject any input with InputError or ConfigError (the CLI's
// exit 2); anything else that escapes — another exception, a crash, a sanitizer report — is a finding.

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/perception_io/trajectory_json.hpp"

namespace fs = std::filesystem;

namespace {

fs::path& workDir() {
  static fs::path dir;
  return dir;
}

void writeFile(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // A private copy of the template recording (SONOPATH_FUZZ_TEMPLATE: depth/000000.png, and cloud.pcd and
  // cloud.ply for the cloud targets), on tmpfs when there is one.
  const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  workDir() = base / ("sonopath-fuzz-" + std::to_string(getpid()));
  fs::remove_all(workDir());
  fs::create_directories(workDir());
  const fs::path rec = workDir() / "rec";
  fs::copy(SONOPATH_FUZZ_TEMPLATE, rec, fs::copy_options::recursive);
  const std::string file = SONOPATH_FUZZ_FILE;
  if (file.rfind("clouds/", 0) == 0) {  // a point-cloud recording instead of depth images
    fs::remove_all(rec / "depth");
    fs::create_directories(rec / "clouds");
    fs::copy_file(rec / ("cloud" + fs::path(file).extension().string()), rec / file);
  }
  fs::remove(rec / "cloud.pcd");
  fs::remove(rec / "cloud.ply");
  std::atexit([] { fs::remove_all(workDir()); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sonopath;
  const std::string file = SONOPATH_FUZZ_FILE;
  // trajectory.json and the MKV stand alone; every other file is one of the recording directory's.
  const bool alone = file == "trajectory.json" || file == "recording.mkv";
  const fs::path path = alone ? workDir() / file : workDir() / "rec" / file;
  writeFile(path, data, size);
  try {
    if (file == "trajectory.json") {
      perception::readTrajectoryJson(path.string());
    } else {
      const auto r = perception::openRecording(alone ? path.string() : (workDir() / "rec").string());
      for (int i = 0; i < r->frameCount() && i < 3; ++i) r->frame(i);
    }
  } catch (const InputError&) {
  } catch (const ConfigError&) {
  }
  return 0;
}
