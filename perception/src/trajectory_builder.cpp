#include "trajectory_builder.hpp"

#include <pcl/kdtree/kdtree_flann.h>

#include <cmath>
#include <limits>
#include <optional>

namespace sonopath::perception {

namespace {

// Candidate skin points at scan-frame abscissa x: every slice segment crossing x on the +y side.
std::vector<Eigen::Vector3d> branchCandidates(const std::vector<std::vector<Eigen::Vector3d>>& local_lines,
                                              double x) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& line : local_lines)
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const auto& a = line[i];
      const auto& b = line[i + 1];
      if ((a.x() - x) * (b.x() - x) > 0 || a.x() == b.x()) continue;
      const Eigen::Vector3d p = a + (x - a.x()) / (b.x() - a.x()) * (b - a);
      if (p.y() > 0) out.push_back(p);
    }
  return out;
}

}  // namespace

BuiltTrajectory buildTrajectory(const SurfaceSlice& slice, const NormalCloud& smoothed,
                                const core::ScanFrame& frame, const PerceptionConfig& c) {
  BuiltTrajectory out;
  if (slice.polylines_m.empty() || smoothed.empty()) {
    out.fail(core::InvalidReason::kScanPlaneMisses);
    return out;
  }
  std::vector<std::vector<Eigen::Vector3d>> local;
  for (const auto& line : slice.polylines_m) {
    std::vector<Eigen::Vector3d> l;
    for (const auto& p : line) l.push_back(frame.toLocal(p));
    local.push_back(std::move(l));
  }
  auto cloud = std::make_shared<NormalCloud>(smoothed);
  pcl::KdTreeFLANN<pcl::PointNormal> tree;
  tree.setInputCloud(cloud);
  const auto k =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(c.normal_neighbours), cloud->size()));
  std::vector<int> idx(static_cast<std::size_t>(k));
  std::vector<float> d2(static_cast<std::size_t>(k));

  const Eigen::Vector3d axis = frame.rotation.col(0);
  for (int i = 0; i < c.traj_points; ++i) {
    const double x = c.trajectoryX(i);
    // The reconstruction may bridge gaps with triangles that no measurement supports (under the chin, across
    // a hole): of the crossings, take the one closest to the measured surface.
    std::optional<Eigen::Vector3d> local_point;
    float gap2 = std::numeric_limits<float>::infinity();
    for (const auto& cand : branchCandidates(local, x)) {
      pcl::PointNormal q;
      q.getVector3fMap() = frame.toParent(cand).cast<float>();
      if (tree.nearestKSearch(q, 1, idx, d2) > 0 && d2[0] < gap2) gap2 = d2[0], local_point = cand;
    }
    if (!local_point) {
      out.miss(core::InvalidReason::kNoSurfaceAt, {.x_m = x});
      continue;
    }
    if (std::sqrt(gap2) > c.max_surface_gap_m) {
      out.miss(core::InvalidReason::kMeasurementTooFar,
               {.x_m = x, .value = std::sqrt(gap2), .limit = c.max_surface_gap_m});
      continue;
    }
    const Eigen::Vector3d skin = frame.toParent(*local_point);
    pcl::PointNormal q;
    q.getVector3fMap() = skin.cast<float>();
    tree.nearestKSearch(q, k, idx, d2);
    // Inward = toward the neck axis. Orient each MLS normal before averaging (their signs are arbitrary).
    const Eigen::Vector3d to_axis = frame.toParent({local_point->x(), 0, 0}) - skin;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (int j : idx) {
      Eigen::Vector3d nj = cloud->points[static_cast<std::size_t>(j)].getNormalVector3fMap().cast<double>();
      if (!nj.allFinite()) continue;
      n += nj.dot(to_axis) < 0 ? -nj : nj;
    }
    if (!(n.norm() > 1e-9)) {
      out.miss(core::InvalidReason::kNoNormal, {.x_m = x});
      continue;
    }
    n.normalize();
    out.add(skin, n, axis, c.depth_under_skin_m);
  }
  out.finish();
  return out;
}

}  // namespace sonopath::perception
