#pragma once
// Pictures of the clinic scene as a person would look at it (the paper's task2_snapshots): MuJoCo's own
// OpenGL renderer in an offscreen OSMesa context, so no display or GPU is needed. One renderer per thread;
// construct it on the thread that renders.

#include <memory>
#include <opencv2/core/mat.hpp>

#include "sonopath/sim/clinic_scene.hpp"

namespace sonopath::sim {

struct SnapshotView {
  Eigen::Vector3d look_at_m = Eigen::Vector3d(0.0, -0.2, 1.2);
  double distance_m = 2.0;
  double azimuth_deg =
      145.0;  // MuJoCo's viewing direction, from +x toward +y: 145° looks from the front right
  double elevation_deg = -18.0;
};

class SceneSnapshot {
 public:
  SceneSnapshot(const ClinicScene& scene, int width = 640, int height = 480);
  ~SceneSnapshot();
  SceneSnapshot(const SceneSnapshot&) = delete;
  SceneSnapshot& operator=(const SceneSnapshot&) = delete;

  cv::Mat render(const SnapshotView& view = {});  // 8-bit BGR, top row first

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonopath::sim
