#pragma once
// The fast path from the neck cloud to the trajectory (perception.method = fast), for the live loop: instead
// of smoothing every point (PCL MLS), meshing and slicing the whole neck (CGAL), fit the skin only where the
// trajectory needs it. In the scan frame's cylindrical coordinates (x along the neck, arc length s = r̄·θ
// from the +y side, radius r from the x-axis) the skin is a height field r(x, s). At each trajectory abscissa
// x_i a weighted quadratic least-squares fit of r over a window (x − x_i, s) — MLS with its reference plane
// fixed to the scan line — gives the skin point (x_i, r, 0) and the inward normal from the fit's slopes.
// The window is wide in s so that it bridges the strip the probe and arm hide on the scan line: the skin
// beside the probe carries the fit across, one-sided if need be, up to fast_max_gap_m from the nearest
// measured point. Three outlier passes drop the points far off the fit (2.5σ, at least 1.5 mm; twice that
// inside the skin, since the probe, fingers and hair stand outside it).

#include "sonopath/core/scan_frame.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception/trajectory_builder.hpp"

namespace sonopath::perception {

// `neck` in the frame's parent (camera) frame, e.g. CylinderCrop::apply's output. Invalid, with the first
// abscissa that failed and why, unless every trajectory point is measured well enough.
BuiltTrajectory fitScanLine(const Cloud& neck, const core::ScanFrame& frame, const PerceptionConfig& config);

}  // namespace sonopath::perception
