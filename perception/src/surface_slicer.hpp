#pragma once
// Reconstructs the smoothed neck surface as a triangle mesh (CGAL advancing-front surface reconstruction)
// and cuts it with the scan frame's XY plane (CGAL Polygon_mesh_slicer). All CGAL code lives in one
// translation unit (surface_slicer.cpp): it is the slowest file of the project to compile.

#include <Eigen/Core>
#include <vector>

#include "mls_smoother.hpp"
#include "sonopath/core/scan_frame.hpp"

namespace sonopath::perception {

struct SurfaceSlice {
  std::vector<std::vector<Eigen::Vector3d>> polylines_m;  // the plane's intersection with the surface
  std::size_t triangles = 0;                              // size of the reconstructed mesh
};

// Cuts the surface through `points` with the plane z = 0 of `frame`.
SurfaceSlice sliceSurface(const NormalCloud& points, const core::ScanFrame& frame);

}  // namespace sonopath::perception
