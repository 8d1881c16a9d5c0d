#include "recording_fixture.hpp"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "sonopath/perception_io/body_tracking_json.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace sonopath::test {

TempDir::TempDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() / ("sonopath-test-" + std::to_string(rd()) + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeMinimalRecording(const fs::path& dir, int frames) {
  fs::create_directories(dir / "depth");
  fs::copy_file(kCalibrationFile, dir / "calibration.json", fs::copy_options::overwrite_existing);
  std::vector<perception::BodyFrame> bodies;
  for (int i = 0; i < frames; ++i) {
    perception::BodyFrame f;
    f.frame_id = i;
    f.timestamp_usec = 1000 + 33333 * i;
    perception::Body b;
    b.id = 1;
    for (int j = 0; j < perception::kJointCount; ++j)
      b.joints_m[static_cast<std::size_t>(j)] = {0.01 * j, 0.0, 1.0};
    f.bodies.push_back(b);
    bodies.push_back(f);
    cv::Mat depth(576, 640, CV_16U, cv::Scalar(1000));
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    cv::imwrite((dir / "depth" / name).string(), depth);
  }
  perception::writeBodyTrackingJson((dir / "body_tracking.json").string(), bodies, "test");
}

}  // namespace sonopath::test
