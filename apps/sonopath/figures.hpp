#pragma once
// The PNGs `sonopath process` writes, drawn with OpenCV.

#include <string>
#include <vector>

#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/ray_table.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::apps {

// (a) Colour-mapped depth with the skeletons, the neck cylinder and the trajectory projected on it.
void drawDepthOverlay(const std::string& path, const perception::RecordingFrame& frame,
                      const perception::FrameResult& result, const perception::CameraIntrinsics& intrinsics);
// (a') The same over the colour image of the frame's capture, every depth point splatted on it.
void drawColourOverlay(const std::string& path, const cv::Mat& colour_bgr,
                       const perception::RecordingFrame& frame, const perception::FrameResult& result,
                       const perception::ColourStream& colour, const perception::RayTable& rays);
// (b) The smoothed neck cloud with the scan-frame axes, the trajectory and the probe poses, in two views.
void drawNeckCloud(const std::string& path, const perception::FrameResult& result);
// (c) The trajectories of all valid frames over time, on the neck: top view and camera view.
void drawTrajectoriesOverTime(const std::string& path, const std::vector<core::ScanTrajectory>& frames,
                              const perception::FrameResult& reference,
                              const perception::CameraIntrinsics& intrinsics);

}  // namespace sonopath::apps
