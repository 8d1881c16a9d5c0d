#include "export_command.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/colour_registration.hpp"
#include "sonopath/perception/depth_points.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/perception_io/output_file.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

namespace {

template <typename Point>
void save(const std::string& out, bool ply, const pcl::PointCloud<Point>& cloud) {
  perception::writeOutputFile(out, "the point cloud", [&](const std::string& p) {
    return (ply ? pcl::io::savePLYFileBinary(p, cloud) : pcl::io::savePCDFileBinary(p, cloud)) >= 0;
  });
}

struct ExportOptions {
  std::string recording, out;
  int frame = 0;
  bool colour = false;
};

int exportFrame(const ExportOptions& o) {
  const std::string& out = o.out;
  auto ext = fs::path(out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" && ext != ".pcd") throw UsageError("--out must end in .ply or .pcd, got '" + out + "'");
  const bool ply = ext == ".ply";
  const fs::path folder = fs::path(out).parent_path();
  if (!folder.empty()) checkOutputDirectory(folder);

  const auto recording = perception::openRecording(o.recording);
  const int index = o.frame;
  if (index >= recording->frameCount())
    throw UsageError("--frame must be in 0.." + std::to_string(recording->frameCount() - 1));
  const auto frame = recording->frame(index);
  if (frame.depth_mm.empty())
    throw InputError(recording->path() + ": a point-cloud recording; its clouds are the export");
  const perception::RayTable rays(recording->depthIntrinsics());
  const auto cloud = perception::unprojectDepth(frame.depth_mm, rays);
  if (!folder.empty()) createOutputDirectory(folder);

  if (!o.colour) {
    save(out, ply, *cloud);
    std::cout << "wrote " << cloud->size() << " points (frame " << index << ", " << frame.depth_mm.cols << "x"
              << frame.depth_mm.rows << " depth, metres, depth-camera frame) to " << out << '\n';
    return 0;
  }
  const auto& colour = recording->colourStream();
  if (!colour) throw InputError(recording->path() + ": no colour track to colour the points with");
  const auto image = recording->colourImage(index);
  if (image.empty())
    throw InputError(recording->path() + ": frame " + std::to_string(index) +
                     "'s capture has no colour image");
  const auto registered = perception::registerColourToDepth(frame.depth_mm, rays, *colour, image);
  pcl::PointCloud<pcl::PointXYZRGB> coloured;
  coloured.reserve(cloud->size());
  int unseen = 0;
  perception::forEachDepthPoint(frame.depth_mm, rays, [&](int u, int v, const Eigen::Vector3f& p) {
    const auto bgr = registered.bgr.at<cv::Vec3b>(v, u);
    pcl::PointXYZRGB q(bgr[2], bgr[1], bgr[0]);
    q.getVector3fMap() = p;
    coloured.push_back(q);
    unseen += registered.seen.at<std::uint8_t>(v, u) == 0;
  });
  save(out, ply, coloured);
  std::cout << "wrote " << coloured.size() << " coloured points (frame " << index << ", "
            << toString(colour->mode) << "; " << unseen << " not seen by the colour camera, black) to " << out
            << '\n';
  return 0;
}

}  // namespace

Command exportCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("export", "One frame's depth as a point cloud (metres, depth-camera frame)");
  app->footer("Writes CLOUD (binary PLY or PCD, by its extension); --colour: coloured by the colour camera.");
  auto o = std::make_shared<ExportOptions>();
  app->add_option("RECORDING", o->recording, "a recording directory or a k4arecorder .mkv")
      ->required()
      ->check(CLI::ExistingPath);
  app->add_option("--frame", o->frame, "the frame's index")->required()->check(CLI::NonNegativeNumber);
  app->add_option("--out", o->out, "CLOUD.ply or CLOUD.pcd")->required()->type_name("CLOUD");
  app->add_flag("--colour", o->colour, "colour each point from the colour image (an .mkv with colour)");
  return {app, [o] { return exportFrame(*o); }};
}

}  // namespace sonopath::apps
