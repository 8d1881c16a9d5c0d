#pragma once
// The neck segmented as a cylinder (docs/conventions.md, "Neck cylinder"): the skin the crop holds pins the
// neck's axis to about a millimetre and a degree, where the skeleton's NECK and HEAD jitter by a centimetre.
// Two fits of the same model, tested against each other: CylinderFit, a robust Levenberg–Marquardt
// least-squares fit of an elliptic cylinder started from the skeleton's frame (what every frame runs,
// ≈ 0.1 ms), and fitNeckCylinderSac (instrumentation/include/sonopath/instrumentation/neck_cylinder_sac.hpp,
// not in the library), PCL's SACSegmentationFromNormals with SACMODEL_CYLINDER (RANSAC on points and normals,
// a circular cylinder; the reference the fast fit is tested and benchmarked against, ≈ 10 ms). Both fix the
// axis's direction and its position across the camera's view; its depth only up to an offset: the camera sees
// the near half of the neck, and an ellipse fitted to a noisy arc comes out larger and deeper (the short-arc
// bias of geometric fits; its covariance does not show it): on a synthetic 60 × 50 mm neck with 1 mm of depth
// noise 0.3 mm deep with 175° of arc in view, 4–9 mm with 130°; on recorded look_away frames 5–14 mm,
// drifting as the head turns. The frame estimate therefore learns that offset against the skeleton and takes
// from the fit how the neck moves in depth (scan_frame_estimator.hpp).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "sonopath/core/scan_frame.hpp"
#include "sonopath/perception/exclusion_capsule.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

struct NeckCylinder {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // on the axis, where the guess frame's origin projects
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();    // unit, on the guess frame's x side (toward HEAD)
  double radius_m = 0;  // the mean radius (an elliptic fit: the mean of its semi-axes)
  double rms_m = 0;     // robust-weighted RMS of the radial residuals
  int points = 0;       // points the fit used
  // Covariance of the axis point across the axis and of the axis direction (radians), each in the basis
  // perpendicular(): the fit's own statistics, with the config's floors added for what the model leaves out.
  Eigen::Matrix2d point_covariance_m2 = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d axis_covariance_rad2 = Eigen::Matrix2d::Zero();

  // Two unit columns perpendicular to the axis and to each other.
  Eigen::Matrix<double, 3, 2> perpendicular() const;
};

// Why a frame has no cylinder: the frame then falls back to the skeleton.
enum class CylinderMiss { kNone, kOccluded, kTooFewPoints, kNoConvergence, kRadius, kTilt, kPoorFit };
const char* cylinderMissName(CylinderMiss miss);

class CylinderFit {
 public:
  explicit CylinderFit(const PerceptionConfig& config);
  // Room for this many points, so that fit() allocates nothing.
  void reserve(std::size_t points);
  // Whether the probe's volume or another person's hand (their exclusion radius around them) reaches into
  // the crop where the fit would look: the skin they hide or press is cut from the arc, and the fit's place
  // across the view moves with what is missing (in the closed loop the scanning probe moved the origin by
  // 4 mm and the trajectory 2° around the neck). Such a frame is no measurement (kOccluded).
  bool occluded(const core::ScanFrame& guess, const std::vector<ExclusionCapsule>& robot,
                const std::vector<Eigen::Vector3d>& hands_m) const;
  // The crop's points with guess-frame x in [cylinder_x_min_m, cylinder_x_max_m]; nullopt (and `miss`) when
  // they do not make a neck.
  std::optional<NeckCylinder> fit(const Cloud& neck, const core::ScanFrame& guess,
                                  CylinderMiss* miss = nullptr);

 private:
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  // Levenberg–Marquardt on local_ from params_; false if it does not converge.
  [[nodiscard]] bool solve();
  // The robust (Cauchy, width width_m) cost of parameters p on local_, with the ellipticity prior.
  double cost(const Vec7& p, double width_m) const;

  PerceptionConfig config_;
  std::vector<Eigen::Vector3d> local_;  // the points used, in the current frame's coordinates
  std::vector<double> residuals_;       // scratch for the robust scale
  // Parameters in the current frame: axis through (0, y0, z0) along (1, βy, βz); ellipse S = [1+e1 e2; e2
  // 1−e1] applied to the offset from the axis; radius r.
  Eigen::Matrix<double, 7, 1> params_;
  Eigen::Matrix<double, 7, 7> covariance_;
  double scale_m_ = 0, rms_m_ = 0;
};

}  // namespace sonopath::perception
