#pragma once
// Azure Kinect Brown–Conrady camera model (rational radial k1..k6, tangential p1/p2), in pixels of one camera
// mode. Same equations as the SDK's intrinsic_transformation.c and as OpenCV's rational model with
// distCoeffs = [k1, k2, p1, p2, k3, k4, k5, k6]. Pixel coordinates are 0-centred: (0,0) is the centre of the
// top-left pixel.

#include <Eigen/Core>
#include <array>
#include <optional>

#include "sonopath/perception/depth_mode.hpp"

namespace sonopath::perception {

// The 14 calibration.json ModelParameters in file order, normalised by the calibration image.
struct RawBrownConrady {
  double cx = 0, cy = 0, fx = 0, fy = 0;
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0;
  double codx = 0, cody = 0, p2 = 0, p1 = 0;
  double metric_radius = 0;  // normalised radius beyond which the model is invalid; 0 = no limit
};

class CameraIntrinsics {
 public:
  CameraIntrinsics() = default;
  // The SDK's mode conversion: f_px = f·W_scaled, c_px = c·W_scaled − crop − 0.5.
  static CameraIntrinsics fromRaw(const RawBrownConrady& raw, const SensorModeGeometry& mode);
  static CameraIntrinsics fromRaw(const RawBrownConrady& raw, DepthMode mode) {
    return fromRaw(raw, geometry(mode));
  }
  // From pixel parameters as a ROS CameraInfo carries them (the Azure Kinect ROS driver's
  // rational_polynomial: K's fx fy cx cy, d = k1 k2 p1 p2 k3 k4 k5 k6). CameraInfo has no metric radius: none
  // is applied.
  static CameraIntrinsics fromPixels(int width, int height, double fx, double fy, double cx, double cy,
                                     const std::array<double, 8>& opencv_distortion);

  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  const RawBrownConrady& distortion() const { return d_; }
  // OpenCV distCoeffs order for cross-checks: k1, k2, p1, p2, k3, k4, k5, k6.
  std::array<double, 8> opencvDistortion() const;

  // Point in the camera frame (any unit) → pixel; nullopt behind the camera or outside the metric radius.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p) const;
  // Pixel → normalised ray (x, y) with z = 1, by Gauss–Newton on the distortion; nullopt where the model is
  // invalid (outside the metric radius, or no convergence).
  std::optional<Eigen::Vector2d> unprojectToRay(const Eigen::Vector2d& pixel) const;
  // Pixel and depth Z (the Kinect's depth is Z, not range) → point in the camera frame.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel, double depth) const;

 private:
  // Normalised undistorted (x, y) → normalised distorted (x_d, y_d), with its Jacobian.
  Eigen::Vector2d distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* jacobian) const;
  // A metric radius of 0 (as colour cameras store) means no limit.
  bool outsideMetricRadius(const Eigen::Vector2d& xy) const {
    return d_.metric_radius > 0 && xy.squaredNorm() > d_.metric_radius * d_.metric_radius;
  }

  RawBrownConrady d_;
  int width_ = 0, height_ = 0;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0;
};

}  // namespace sonopath::perception
