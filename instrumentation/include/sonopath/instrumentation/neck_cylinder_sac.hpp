#pragma once
// The neck-cylinder fit's reference, for tests and benchmarks only: PCL's SACSegmentationFromNormals with
// SACMODEL_CYLINDER (RANSAC on points and normals, a circular cylinder) on the points perception's
// CylinderFit fits, checked as it checks its own (perception/neck_cylinder.hpp).

#include <optional>

#include "neck_cylinder.hpp"

namespace sonopath::instrumentation {

// Normals from normal_neighbours neighbours. Deterministic (PCL seeds its sampler with a constant).
std::optional<perception::NeckCylinder> fitNeckCylinderSac(const perception::Cloud& neck,
                                                           const core::ScanFrame& guess,
                                                           const perception::PerceptionConfig& config,
                                                           perception::CylinderMiss* miss = nullptr);

}  // namespace sonopath::instrumentation
