#pragma once
// A virtual Azure Kinect depth camera: casts MuJoCo rays through the real lens model's per-pixel
// rays (Brown–Conrady, so the distortion is in the image exactly as a real device has it) and adds the
// sensor's errors: noise σ = sigma_at_1m·(Z / 1 m)², rounding to whole mm, dropped pixels at grazing angles,
// and no return outside the depth mode's operating range. Chosen over the OpenGL renderer because rays give
// exact depth through a distorted lens with no resampling. Rays go in 16×16-pixel tiles, each tested only
// against the geoms its cone can reach (ClinicScene::geomsInCone), and the neck is hit as the exact surface
// (NeckSurface) its 96-sided mesh approximates: off the neck the depth equals mj_ray's over all geoms pixel
// for pixel, on it to the millimetre (tested); a frame costs about a sixth of mj_ray per pixel.

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <random>
#include <vector>

#include "sonopath/perception/ray_table.hpp"
#include "sonopath/sim/clinic_scene.hpp"

namespace sonopath::sim {

struct DepthNoise {
  double sigma_at_1m_m = 0.0015;
  double grazing_cos_drop = 0.15;  // |cos| of the incidence angle below which a pixel never returns
  double grazing_cos_keep = 0.35;  // above which it always does (linear in between)
};

class VirtualKinect {
 public:
  VirtualKinect(const perception::CameraIntrinsics& intrinsics, perception::DepthMode mode,
                const Eigen::Isometry3d& world_from_camera, const DepthNoise& noise = {});

  // 16-bit depth in mm, 0 = no return. Noise is drawn from rng; pass noise-free = true for the clean image.
  cv::Mat render(const ClinicScene& scene, std::mt19937_64& rng, bool noise_free = false) const;
  // True if the camera measures the surface point `p_world` with normal `normal_world`: nothing in front of
  // it, and not so grazing that the sensor may drop it.
  bool measures(const ClinicScene& scene, const Eigen::Vector3d& p_world, const Eigen::Vector3d& normal_world,
                double tolerance_m = 0.003) const;

  const Eigen::Isometry3d& worldFromCamera() const { return world_from_camera_; }
  const perception::CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const perception::RayTable& rays() const { return rays_; }

  // A camera at `eye` looking at `target`, Kinect axes (+X right, +Y down, +Z forward), world z up.
  static Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

 private:
  perception::CameraIntrinsics intrinsics_;
  perception::RayTable rays_;
  Eigen::Isometry3d world_from_camera_;
  DepthNoise noise_;
  std::pair<double, double> range_m_;
  struct Tile {
    int u0, v0, u1, v1;  // pixels [u0, u1) × [v0, v1)
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    double half_angle_rad = 0;
  };
  std::vector<Tile> tiles_;                  // those with a valid pixel
  std::vector<Eigen::Vector3d> directions_;  // per pixel, world frame, camera z = 1
};

}  // namespace sonopath::sim
