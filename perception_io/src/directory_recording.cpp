#include "directory_recording.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <utility>

#include "cloud_header.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/body_tracking_json.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/perception_io/input_file.hpp"
#include "sonopath/perception_io/recording_yaml.hpp"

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
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    std::error_code type_ec;  // a dangling link: not a frame, and no reason to stop listing
    if (!it->is_regular_file(type_ec)) continue;
    const auto& entry = *it;
    const auto ext = lowerExtension(entry.path());
    if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
      out.push_back(entry.path().string());
  }
  if (ec) throw InputError(dir.string() + ": cannot list the directory (" + ec.message() + ")");
  std::sort(out.begin(), out.end());
  return out;
}

// A PNG's width and height from its signature and IHDR chunk; nullopt if the bytes do not start a PNG.
std::optional<std::pair<std::uint32_t, std::uint32_t>> pngSize(const std::string& bytes) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 24 || std::memcmp(bytes.data(), kSignature, 8) != 0 || bytes.compare(12, 4, "IHDR") != 0)
    return std::nullopt;
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return std::pair{be32(16), be32(20)};
}

}  // namespace

DirectoryRecording::DirectoryRecording(const std::string& dir, const std::optional<std::string>& bodies_json)
    : dir_(dir) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir + ": recording directory does not exist");
  const auto calib = root / "calibration.json";
  if (!fs::exists(calib)) throw InputError(calib.string() + ": missing (the factory calibration)");
  calibration_ = readCalibrationJson(calib.string());
  if (const auto yaml = root / "recording.yaml"; fs::exists(yaml)) config_ = readRecordingYaml(yaml.string());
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
  const std::string bytes = readInputFile(file, "depth image");
  const auto undecodable = [&] {
    return InputError(file + ": cannot decode image (truncated or not a PNG)");
  };
  // The size from the PNG header before decoding: OpenCV asserts on a header that announces 60000 × 60000.
  const auto size = pngSize(bytes);
  if (!size || bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) throw undecodable();
  const auto g = geometry(config_.depth_mode);
  if (size->first != static_cast<std::uint32_t>(g.width) ||
      size->second != static_cast<std::uint32_t>(g.height))
    throw InputError(file + ": depth image is " + std::to_string(size->first) + "x" +
                     std::to_string(size->second) + " but " + toString(config_.depth_mode) + " is " +
                     std::to_string(g.width) + "x" + std::to_string(g.height));
  cv::Mat img;
  try {
    img = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {  // a corrupt stream OpenCV does not simply refuse
  }
  if (img.empty() || img.cols != g.width || img.rows != g.height) throw undecodable();
  if (img.depth() != CV_16U || img.channels() != 1)
    throw InputError(file + ": depth image must be 16-bit single-channel (mm), got " +
                     std::to_string(img.elemSize1() * 8) + "-bit with " + std::to_string(img.channels()) +
                     " channel(s)");
  return img;
}

Cloud::Ptr DirectoryRecording::readCloud(const std::string& file) const {
  auto raw = std::make_shared<Cloud>();
  const bool ply = lowerExtension(file) == ".ply";
  if (detail::readCloudHeader(file, ply ? detail::CloudFormat::kPly : detail::CloudFormat::kPcd).points == 0)
    return raw;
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
