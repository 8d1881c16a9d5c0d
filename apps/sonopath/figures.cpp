#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "sonopath/perception/depth_points.hpp"
#include "sonopath/perception_io/output_file.hpp"

namespace sonopath::apps {

namespace {

using perception::JointId;

const cv::Scalar kWhite(255, 255, 255), kRed(40, 40, 230), kGreen(60, 200, 60), kBlue(230, 120, 40);
const cv::Scalar kYellow(0, 220, 255), kMagenta(220, 60, 220), kOrange(0, 140, 255), kGrey(150, 150, 150);

void save(const std::string& path, const cv::Mat& img) {
  perception::writeOutputFile(path, "picture", [&](const std::string& p) { return cv::imwrite(p, img); });
}

void label(cv::Mat& img, const std::string& text, cv::Point at, double scale = 0.5,
           cv::Scalar colour = kWhite) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

cv::Scalar timeColour(double s) {  // 0..1 → colormap
  cv::Mat one(1, 1, CV_8U, cv::Scalar(static_cast<int>(std::clamp(s, 0.0, 1.0) * 255)));
  cv::Mat c;
  cv::applyColorMap(one, c, cv::COLORMAP_VIRIDIS);
  const auto v = c.at<cv::Vec3b>(0, 0);
  return cv::Scalar(v[0], v[1], v[2]);
}

// Orthographic view looking along `forward` with `up` up the screen (a proper rotation: no mirror images).
struct Ortho {
  Ortho(const Eigen::Vector3d& forward, const Eigen::Vector3d& up, const Eigen::Vector3d& c, double scale,
        cv::Point off)
      : centre(c), px_per_m(scale), offset(off) {
    const Eigen::Vector3d f = forward.normalized();
    const Eigen::Vector3d right = f.cross(up).normalized();
    view.row(0) = right.transpose();
    view.row(1) = f.cross(right).transpose();
    view.row(2) = f.transpose();
  }
  Eigen::Matrix3d view;
  Eigen::Vector3d centre;
  double px_per_m;
  cv::Point offset;
  cv::Point2d operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d l = view * (p - centre);
    return {offset.x + l.x() * px_per_m, offset.y + l.y() * px_per_m};
  }
  double depth(const Eigen::Vector3d& p) const { return (view * (p - centre)).z(); }
};

void polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, cv::Scalar c, int thickness) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    cv::line(img, pts[i], pts[i + 1], c, thickness, cv::LINE_AA);
}

void drawAxes(cv::Mat& img, const Ortho& o, const core::ScanFrame& f, double len) {
  const cv::Scalar colours[3] = {kRed, kGreen, kBlue};
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const auto end = o(f.origin_m + len * f.rotation.col(a));
    cv::arrowedLine(img, o(f.origin_m), end, colours[a], 2, cv::LINE_AA, 0, 0.15);
    label(img, names[a], end + cv::Point2d(4, 4), 0.5, colours[a]);
  }
}

// The neck cloud a frame's result holds: MLS-smoothed (reference pipeline) or, from the fast path, which
// smooths nothing, the cropped measurement itself.
std::vector<Eigen::Vector3d> neckPoints(const perception::FrameResult& r) {
  std::vector<Eigen::Vector3d> out;
  if (r.neck_smoothed && !r.neck_smoothed->empty()) {
    for (const auto& p : r.neck_smoothed->points) out.push_back(p.getVector3fMap().cast<double>());
  } else if (r.neck_raw) {
    for (const auto& p : r.neck_raw->points) out.push_back(p.getVector3fMap().cast<double>());
  }
  return out;
}

void drawCloudPanel(cv::Mat& img, const Ortho& o, const perception::FrameResult& r,
                    const std::vector<Eigen::Vector3d>& cloud, const std::string& title) {
  // Shade by depth along the view so the surface's shape reads.
  double dmin = 1e9, dmax = -1e9;
  for (const auto& q : cloud) {
    const double d = o.depth(q);
    dmin = std::min(dmin, d), dmax = std::max(dmax, d);
  }
  std::vector<std::pair<double, cv::Point2d>> pts;
  for (const auto& q : cloud) pts.emplace_back(o.depth(q), o(q));
  std::sort(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.first > b.first; });  // far first
  for (const auto& [d, px] : pts) {
    const int g = static_cast<int>(230 - 170 * (d - dmin) / std::max(dmax - dmin, 1e-6));
    cv::circle(img, px, 1, cv::Scalar(g, g, g), -1);
  }
  const auto& t = r.trajectory;
  if (t.valid) {
    std::vector<cv::Point2d> skin, probe;
    for (const auto& p : t.skin_points_m) skin.push_back(o(p));
    for (const auto& p : t.poses) probe.push_back(o(p.position_m));
    for (std::size_t i = 0; i < t.skin_points_m.size(); i += 10)
      cv::line(img, skin[i], o(t.skin_points_m[i] + 0.03 * t.normals[i]), kOrange, 1, cv::LINE_AA);
    polyline(img, skin, kRed, 2);
    polyline(img, probe, kMagenta, 2);
  }
  drawAxes(img, o, t.frame, 0.05);
  label(img, title, {10, 22}, 0.55);
}

using Projector = std::function<std::optional<cv::Point2d>(const Eigen::Vector3d&)>;

// The skeletons, the neck cylinder, the trajectory and the frame's status, through `project` (depth-camera
// frame → picture pixel).
void drawSceneLayers(cv::Mat& img, const Projector& project, const perception::RecordingFrame& frame,
                     const perception::FrameResult& r) {
  for (std::size_t b = 0; b < frame.bodies.size(); ++b) {
    const bool patient = r.roles.patient && *r.roles.patient == b;
    const cv::Scalar c = patient ? kGreen : kOrange;
    const auto& body = frame.bodies[b];
    for (int j = 1; j < perception::kJointCount; ++j) {
      const auto a = project(body.joints_m[static_cast<std::size_t>(j)]);
      const auto p = project(body.joints_m[static_cast<std::size_t>(perception::kJointParents[j])]);
      if (a && p) cv::line(img, *a, *p, c, 1, cv::LINE_AA);
      if (a) cv::circle(img, *a, 2, c, -1, cv::LINE_AA);
    }
    if (const auto head = project(body.joint(JointId::kHead)))
      label(img, (patient ? "patient " : "other ") + std::to_string(body.id), *head + cv::Point2d(8, -8),
            0.45, c);
  }
  if (r.cropped) {
    // Cylinder outline: end rings and four generatrices.
    const auto& cyl = r.crop;
    for (double x : {cyl.x_min_m, cyl.x_max_m}) {
      std::vector<cv::Point2d> ring;
      for (int i = 0; i <= 48; ++i) {
        const double a = 2 * M_PI * i / 48;
        if (auto p = project(cyl.frame.toParent({x, cyl.radius_m * std::cos(a), cyl.radius_m * std::sin(a)})))
          ring.push_back(*p);
      }
      polyline(img, ring, kYellow, 1);
    }
    for (int i = 0; i < 4; ++i) {
      const double a = M_PI / 2 * i;
      const Eigen::Vector3d side(0, cyl.radius_m * std::cos(a), cyl.radius_m * std::sin(a));
      const auto p0 = project(cyl.frame.toParent(side + Eigen::Vector3d(cyl.x_min_m, 0, 0)));
      const auto p1 = project(cyl.frame.toParent(side + Eigen::Vector3d(cyl.x_max_m, 0, 0)));
      if (p0 && p1) cv::line(img, *p0, *p1, kYellow, 1, cv::LINE_AA);
    }
  }
  const auto& t = r.trajectory;
  if (t.valid) {
    std::vector<cv::Point2d> skin;
    for (const auto& p : t.skin_points_m)
      if (auto q = project(p)) skin.push_back(*q);
    polyline(img, skin, kRed, 2);
    label(img, "frame " + std::to_string(t.index) + ": trajectory (red), neck cylinder (yellow)", {8, 20},
          0.45);
  } else {
    // Reasons are long: the part after the first colon goes on a second line.
    const std::string reason = t.reasonText();
    const auto colon = reason.find(": ");
    label(img, "frame " + std::to_string(t.index) + " invalid: " + reason.substr(0, colon), {8, 20}, 0.45);
    if (colon != std::string::npos) label(img, reason.substr(colon + 2), {8, 40}, 0.4);
  }
}

cv::Mat depthColours(const cv::Mat& depth_mm) {
  cv::Mat scaled, img;
  depth_mm.convertTo(scaled, CV_8U, 255.0 / 2500.0, -255.0 * 400.0 / 2500.0);  // 0.4 … 2.9 m
  cv::applyColorMap(scaled, img, cv::COLORMAP_TURBO);
  return img;
}

}  // namespace

void drawDepthOverlay(const std::string& path, const perception::RecordingFrame& frame,
                      const perception::FrameResult& r, const perception::CameraIntrinsics& intr) {
  // Binned modes are small: draw at an integer zoom so that the picture is at least 640 px wide.
  const int zoom = std::max(1, (640 + intr.width() - 1) / intr.width());
  cv::Mat img(intr.height(), intr.width(), CV_8UC3, cv::Scalar(0, 0, 0));
  if (!frame.depth_mm.empty()) {
    img = depthColours(frame.depth_mm);
    img.setTo(cv::Scalar(0, 0, 0), frame.depth_mm == 0);
  }
  cv::resize(img, img, {}, zoom, zoom, cv::INTER_NEAREST);
  drawSceneLayers(
      img,
      [&](const Eigen::Vector3d& p) -> std::optional<cv::Point2d> {
        const auto px = intr.project(p);
        if (!px) return std::nullopt;
        return cv::Point2d((px->x() + 0.5) * zoom - 0.5, (px->y() + 0.5) * zoom - 0.5);  // pixel centres
      },
      frame, r);
  label(img, "depth 0.4 m (blue) .. 2.9 m (red); black = no return", {8, img.rows - 10}, 0.45);
  save(path, img);
}

void drawColourOverlay(const std::string& path, const cv::Mat& colour_bgr,
                       const perception::RecordingFrame& frame, const perception::FrameResult& r,
                       const perception::ColourStream& colour, const perception::RayTable& rays) {
  // At most 1280 px wide; every valid depth pixel is splatted on the colour image, coloured by its depth,
  // so the registration can be judged at the edges of objects.
  const double scale = std::min(1.0, 1280.0 / colour_bgr.cols);
  const Projector project = [&](const Eigen::Vector3d& p) -> std::optional<cv::Point2d> {
    const auto px = colour.intrinsics.project(colour.colour_from_depth * p);
    if (!px) return std::nullopt;
    return cv::Point2d((px->x() + 0.5) * scale - 0.5, (px->y() + 0.5) * scale - 0.5);
  };
  cv::Mat img;
  cv::resize(colour_bgr, img, {}, scale, scale, cv::INTER_AREA);
  if (!frame.depth_mm.empty()) {
    const cv::Mat depth_colours = depthColours(frame.depth_mm);
    cv::Mat layer = img.clone();
    perception::forEachDepthPoint(frame.depth_mm, rays, [&](int u, int v, const Eigen::Vector3f& p) {
      const auto q = project(p.cast<double>());
      if (q && q->x >= 0 && q->y >= 0 && q->x < img.cols && q->y < img.rows)
        layer.at<cv::Vec3b>(static_cast<int>(q->y), static_cast<int>(q->x)) =
            depth_colours.at<cv::Vec3b>(v, u);
    });
    cv::addWeighted(layer, 0.45, img, 0.55, 0.0, img);
  }
  drawSceneLayers(img, project, frame, r);
  label(img,
        "colour " + perception::toString(colour.mode) +
            " with the depth points over it (0.4 m blue .. 2.9 m red)",
        {8, img.rows - 10}, 0.45);
  save(path, img);
}

void drawNeckCloud(const std::string& path, const perception::FrameResult& r) {
  constexpr int kPanel = 520;
  cv::Mat img(kPanel, 2 * kPanel, CV_8UC3, cv::Scalar(30, 30, 30));
  const auto cloud = neckPoints(r);
  if (cloud.empty()) {
    label(img, "no neck cloud: " + r.trajectory.reasonText(), {10, 40});
    save(path, img);
    return;
  }
  const std::string kind = r.neck_smoothed && !r.neck_smoothed->empty() ? "" : "unsmoothed, ";
  const auto& f = r.trajectory.frame;
  const Eigen::Vector3d centre = f.toParent({0.04, 0, 0});
  constexpr double kScale = 2600;  // px per m
  const Eigen::Vector3d x = f.rotation.col(0), y = f.rotation.col(1);
  cv::Mat left = img(cv::Rect(0, 0, kPanel, kPanel)), right = img(cv::Rect(kPanel, 0, kPanel, kPanel));
  // Side view: at the scan site from outside (along −y), neck axis up. Top view: down the neck, y up.
  drawCloudPanel(left, Ortho(-y, x, centre, kScale, {kPanel / 2, kPanel / 2}), r, cloud,
                 kind + "side view (toward the artery, axis up)");
  drawCloudPanel(right, Ortho(-x, y, f.origin_m, kScale, {kPanel / 2, kPanel / 2}), r, cloud,
                 kind + "top view (down the neck, y up)");
  label(img, "red: skin trajectory, magenta: probe 3 cm under the skin, orange: inward normals; 1 cm = 26 px",
        {10, kPanel - 12}, 0.45);
  save(path, img);
}

void drawTrajectoriesOverTime(const std::string& path, const std::vector<core::ScanTrajectory>& frames,
                              const perception::FrameResult& reference,
                              const perception::CameraIntrinsics& intr) {
  constexpr int kPanel = 520;
  cv::Mat img(kPanel + 60, 2 * kPanel, CV_8UC3, cv::Scalar(30, 30, 30));
  std::vector<const core::ScanTrajectory*> valid;
  for (const auto& f : frames)
    if (f.valid) valid.push_back(&f);
  if (valid.empty()) {
    label(img, "no valid frame", {10, 40});
    save(path, img);
    return;
  }
  const double t0 = 1e-6 * static_cast<double>(frames.front().timestamp_usec);
  const double t1 = std::max(t0 + 1e-3, 1e-6 * static_cast<double>(frames.back().timestamp_usec));
  const auto colourOf = [&](const core::ScanTrajectory& f) {
    return timeColour((1e-6 * static_cast<double>(f.timestamp_usec) - t0) / (t1 - t0));
  };

  // Top view down the mean neck axis, centred on the mean origin.
  // Centred between the neck axis and the skin so both the origins and the trajectories are in view.
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), o = Eigen::Vector3d::Zero();
  for (const auto* f : valid)
    x += f->frame.rotation.col(0), o += 0.5 * (f->frame.origin_m + f->skin_points_m.front());
  x.normalize();
  o /= static_cast<double>(valid.size());
  cv::Mat left = img(cv::Rect(0, 0, kPanel, kPanel));
  const Ortho ortho(-x, o, o, 2600, {kPanel / 2, kPanel / 2});  // down the neck, the camera at the bottom
  for (const auto& p : neckPoints(reference)) cv::circle(left, ortho(p), 1, kGrey, -1);
  for (const auto* f : valid) {
    std::vector<cv::Point2d> pts;
    for (const auto& p : f->skin_points_m) pts.push_back(ortho(p));
    polyline(left, pts, colourOf(*f), 2);
    cv::line(left, ortho(f->frame.origin_m), ortho(f->frame.origin_m + 0.05 * f->frame.rotation.col(1)),
             colourOf(*f), 1, cv::LINE_AA);
  }
  label(left, "down the neck (camera below): y-axes, trajectories", {10, 22}, 0.5);

  // Camera view, zoomed so the neck cylinder fills the panel.
  cv::Mat cam = img(cv::Rect(kPanel, 0, kPanel, kPanel));
  const cv::Rect roi =
      reference.cropped ? reference.crop.imageBounds(intr) : cv::Rect(0, 0, intr.width(), intr.height());
  const double zoom = 0.9 * kPanel / std::max(1, std::max(roi.width, roi.height));
  const cv::Point2d roi_centre(roi.x + 0.5 * roi.width, roi.y + 0.5 * roi.height);
  const auto toPanel = [&](const Eigen::Vector3d& p) -> std::optional<cv::Point2d> {
    const auto px = intr.project(p);
    if (!px) return std::nullopt;
    return cv::Point2d(kPanel / 2 + zoom * (px->x() - roi_centre.x),
                       kPanel / 2 + zoom * (px->y() - roi_centre.y));
  };
  if (reference.neck_raw)
    for (const auto& p : reference.neck_raw->points)
      if (auto q = toPanel(p.getVector3fMap().cast<double>())) cv::circle(cam, *q, 1, kGrey, -1);
  for (const auto* f : valid) {
    std::vector<cv::Point2d> pts;
    for (const auto& p : f->skin_points_m)
      if (auto q = toPanel(p)) pts.push_back(*q);
    polyline(cam, pts, colourOf(*f), 2);
  }
  char zoom_text[64];
  std::snprintf(zoom_text, sizeof zoom_text, "camera view (x%.1f): trajectories on the neck", zoom);
  label(cam, zoom_text, {10, 22}, 0.5);

  // Colour bar: time.
  for (int i = 0; i < 2 * kPanel - 40; ++i)
    cv::line(img, {20 + i, kPanel + 12}, {20 + i, kPanel + 28}, timeColour(i / (2.0 * kPanel - 41)));
  char buf[96];
  std::snprintf(buf, sizeof buf, "time %.1f s", 0.0);
  label(img, buf, {20, kPanel + 50}, 0.45);
  std::snprintf(buf, sizeof buf, "%.1f s   (%zu valid of %zu frames)", t1 - t0, valid.size(), frames.size());
  label(img, buf, {2 * kPanel - 330, kPanel + 50}, 0.45);
  save(path, img);
}

}  // namespace sonopath::apps
