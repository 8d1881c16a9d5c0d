// The only CGAL translation unit (compile cost ~1 minute, >2 GB): keep CGAL out of every other file.
#include "surface_slicer.hpp"

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>

#include <array>

namespace sonopath::perception {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point3>;
namespace PMP = CGAL::Polygon_mesh_processing;
}  // namespace

SurfaceSlice sliceSurface(const NormalCloud& cloud, const core::ScanFrame& frame) {
  SurfaceSlice out;
  if (cloud.size() < 3) return out;
  std::vector<Point3> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud.points) points.emplace_back(p.x, p.y, p.z);

  std::vector<std::array<std::size_t, 3>> facets;
  CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(), std::back_inserter(facets));
  if (facets.empty()) return out;

  // AFSR's facets are not consistently oriented; the slicer needs a valid polygon mesh.
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(facets.size());
  for (const auto& f : facets) polygons.push_back({f[0], f[1], f[2]});
  PMP::orient_polygon_soup(points, polygons);
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  out.triangles = mesh.number_of_faces();
  if (mesh.is_empty()) return out;

  const Eigen::Vector3d n = frame.rotation.col(2);
  const Kernel::Plane_3 plane(n.x(), n.y(), n.z(), -n.dot(frame.origin_m));
  CGAL::Polygon_mesh_slicer<Mesh, Kernel> slicer(mesh);
  std::vector<std::vector<Point3>> polylines;
  slicer(plane, std::back_inserter(polylines));
  for (const auto& pl : polylines) {
    std::vector<Eigen::Vector3d> line;
    line.reserve(pl.size());
    for (const auto& p : pl) line.emplace_back(p.x(), p.y(), p.z());
    out.polylines_m.push_back(std::move(line));
  }
  return out;
}

}  // namespace sonopath::perception
