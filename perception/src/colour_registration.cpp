#include "sonopath/perception/colour_registration.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "sonopath/core/error.hpp"
#include "sonopath/perception/depth_points.hpp"

namespace sonopath::perception {

namespace {

// Occlusion test on a coarse depth buffer of the colour image: a depth pixel covers about two colour pixels
// at 720p, so cells of 4 px leave no holes for farther points to show through; a point more than 2 cm behind
// the nearest point of its cell is hidden.
constexpr int kCell_px = 4;
constexpr float kHiddenBehind_m = 0.02f;

}  // namespace

RegisteredColour registerColourToDepth(const cv::Mat& depth_mm, const RayTable& rays,
                                       const ColourStream& colour, const cv::Mat& colour_bgr) {
  const auto& ci = colour.intrinsics;
  if (colour_bgr.type() != CV_8UC3 || colour_bgr.cols != ci.width() || colour_bgr.rows != ci.height())
    throw InputError("colour image is " + std::to_string(colour_bgr.cols) + "x" +
                     std::to_string(colour_bgr.rows) + " but " + toString(colour.mode) + " is " +
                     std::to_string(ci.width()) + "x" + std::to_string(ci.height()));
  if (depth_mm.type() != CV_16UC1 || depth_mm.cols != rays.width() || depth_mm.rows != rays.height())
    throw InputError("depth image does not match the depth camera");
  const Eigen::Isometry3f to_colour = colour.colour_from_depth.cast<float>();
  struct Hit {
    int u, v;
    cv::Point2f px;
    float z;
  };
  std::vector<Hit> hits;
  const int cells_x = (ci.width() + kCell_px - 1) / kCell_px,
            cells_y = (ci.height() + kCell_px - 1) / kCell_px;
  std::vector<float> nearest(static_cast<std::size_t>(cells_x) * cells_y,
                             std::numeric_limits<float>::infinity());
  const auto cell = [&](const cv::Point2f& px) {
    return static_cast<std::size_t>(static_cast<int>(px.y) / kCell_px) * cells_x +
           static_cast<std::size_t>(px.x) / kCell_px;
  };
  forEachDepthPoint(depth_mm, rays, [&](int u, int v, const Eigen::Vector3f& p) {
    const Eigen::Vector3f q = to_colour * p;
    const auto px = ci.project(q.cast<double>());
    if (!px) return;
    // 0-centred pixel coordinates: pixel i covers [i − 0.5, i + 0.5).
    const cv::Point2f at(static_cast<float>(px->x() + 0.5), static_cast<float>(px->y() + 0.5));
    if (!(at.x >= 0 && at.y >= 0 && at.x < ci.width() && at.y < ci.height())) return;
    hits.push_back({u, v, at, q.z()});
    auto& n = nearest[cell(at)];
    n = std::min(n, q.z());
  });
  RegisteredColour out{cv::Mat(depth_mm.size(), CV_8UC3, cv::Scalar(0, 0, 0)),
                       cv::Mat(depth_mm.size(), CV_8UC1, cv::Scalar(0))};
  for (const auto& h : hits) {
    if (h.z > nearest[cell(h.px)] + kHiddenBehind_m) continue;
    out.bgr.at<cv::Vec3b>(h.v, h.u) =
        colour_bgr.at<cv::Vec3b>(static_cast<int>(h.px.y), static_cast<int>(h.px.x));
    out.seen.at<std::uint8_t>(h.v, h.u) = 255;
  }
  return out;
}

}  // namespace sonopath::perception
