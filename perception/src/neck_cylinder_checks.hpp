#pragma once
// What both neck-cylinder fits share (CylinderFit here; PCL's RANSAC reference in the test support): the
// points they fit, the checks a fit must pass and the model's uncertainty floors.

#include <Eigen/Core>
#include <optional>

#include "neck_cylinder.hpp"

namespace sonopath::perception::detail {

// The point on the line (p, axis) nearest q.
Eigen::Vector3d onAxis(const Eigen::Vector3d& p, const Eigen::Vector3d& axis, const Eigen::Vector3d& q);
// The crop's point in the guess frame's coordinates, if it lies in the fit's range along the axis.
std::optional<Eigen::Vector3d> inRange(const pcl::PointXYZ& p, const core::ScanFrame& guess,
                                       const PerceptionConfig& c);
// A fit that does not describe a neck is no measurement: its radius, its tilt from the skeleton's axis and
// its residual decide.
std::optional<NeckCylinder> checked(const NeckCylinder& c, const core::ScanFrame& guess,
                                    const PerceptionConfig& config, CylinderMiss* miss);
// The floors: a neck is not exactly a cylinder, which the residuals do not show as noise.
void addModelUncertainty(NeckCylinder& c, const PerceptionConfig& config);

}  // namespace sonopath::perception::detail
