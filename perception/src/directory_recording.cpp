#include "directory_recording.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "cloud_header.hpp"
#include "sonopath/perception/body_tracking_json.hpp"
#include "sonopath/perception/input_error.hpp"

namespace fs = std::filesystem;

namespace sonopath::perception {

namespace {

std::string lowerExtension(const fs::path& file) {
  auto ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::vector<std::string> listFiles(const fs::path& dir, const std::vector<std::string>& extensions) {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const auto ext = lowerExtension(entry.path());
    if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
      out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

DirectoryRecording::DirectoryRecording(const std::string& dir, const std::optional<std::string>& bodies_json)
    : dir_(dir) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir + ": recording directory does not exist");
  const auto calib = root / "calibration.json";
  if (!fs::exists(calib)) throw InputError(calib.string() + ": missing (the factory calibration)");
  calibration_ = DeviceCalibration::fromFile(calib.string());
  if (const auto yaml = root / "recording.yaml"; fs::exists(yaml))
    config_ = RecordingConfig::fromFile(yaml.string());
  const fs::path body = bodies_json ? fs::path(*bodies_json) : root / "body_tracking.json";
  if (!fs::exists(body)) throw InputError(body.string() + ": missing (the body-tracking output)");
  bodies_ = readBodyTrackingJson(body.string());

  if (fs::is_directory(root / "depth")) {
    files_ = listFiles(root / "depth", {".png"});
  } else if (fs::is_directory(root / "clouds")) {
    files_ = listFiles(root / "clouds", {".pcd", ".ply"});
    clouds_ = true;
  } else {
    throw InputError(dir + ": neither a depth/ nor a clouds/ folder");
  }
  if (files_.empty()) throw InputError(dir + (clouds_ ? "/clouds" : "/depth") + ": no frames");
  if (files_.size() != bodies_.size())
    throw InputError(dir + ": " + std::to_string(files_.size()) + (clouds_ ? " clouds" : " depth images") +
                     " but " + (bodies_json ? *bodies_json : "body_tracking.json") + " has " +
                     std::to_string(bodies_.size()) + " frames");
}

cv::Mat DirectoryRecording::readDepth(const std::string& file) const {
  const cv::Mat img = cv::imread(file, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw InputError(file + ": cannot decode image (missing, truncated or not a PNG)");
  if (img.depth() != CV_16U || img.channels() != 1)
    throw InputError(file + ": depth image must be 16-bit single-channel (mm), got " +
                     std::to_string(img.elemSize1() * 8) + "-bit with " + std::to_string(img.channels()) +
                     " channel(s)");
  const auto g = geometry(config_.depth_mode);
  if (img.cols != g.width || img.rows != g.height)
    throw InputError(file + ": depth image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                     " but " + toString(config_.depth_mode) + " is " + std::to_string(g.width) + "x" +
                     std::to_string(g.height));
  return img;
}

Cloud::Ptr DirectoryRecording::readCloud(const std::string& file) const {
  auto raw = std::make_shared<Cloud>();
  if (detail::readCloudHeader(file).points == 0) return raw;
  const bool ply = lowerExtension(file) == ".ply";
  const int rc = ply ? pcl::io::loadPLYFile(file, *raw) : pcl::io::loadPCDFile(file, *raw);
  if (rc < 0) throw InputError(file + ": cannot read point cloud");
  // NaN is PCL's "no return" marker in organised clouds: drop those points.
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(raw->size());
  for (const auto& p : raw->points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) cloud->push_back(p);
  return cloud;
}

RecordingFrame DirectoryRecording::frame(int index) const {
  if (index < 0 || index >= frameCount())
    throw InputError(dir_ + ": frame " + std::to_string(index) + " out of range");
  const auto& b = bodies_[static_cast<std::size_t>(index)];
  RecordingFrame f;
  f.index = index;
  f.timestamp_usec = b.timestamp_usec;
  f.bodies = b.bodies;
  const auto& file = files_[static_cast<std::size_t>(index)];
  if (clouds_)
    f.cloud_m = readCloud(file);
  else
    f.depth_mm = readDepth(file);
  return f;
}

cv::Mat DirectoryRecording::colourImage(int) const {
  throw InputError(dir_ + ": a directory recording has no colour track");
}

}  // namespace sonopath::perception
