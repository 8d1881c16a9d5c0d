#include "sonopath/core/invalid_reason.hpp"

#include <array>
#include <cmath>
#include <ostream>
#include <sstream>
#include <utility>

namespace sonopath::core {

namespace {

constexpr std::array<std::pair<InvalidReason, const char*>, 16> kNames{{
    {InvalidReason::kNone, "none"},
    {InvalidReason::kNoPatient, "no_patient"},
    {InvalidReason::kDegenerateSkeleton, "degenerate_skeleton"},
    {InvalidReason::kOriginUncertain, "origin_uncertain"},
    {InvalidReason::kAzimuthUncertain, "azimuth_uncertain"},
    {InvalidReason::kNeckOccluded, "neck_occluded"},
    {InvalidReason::kPoorFit, "poor_fit"},
    {InvalidReason::kScanPlaneMisses, "scan_plane_misses"},
    {InvalidReason::kNoSurfaceAt, "no_surface_at"},
    {InvalidReason::kMeasurementTooFar, "measurement_too_far"},
    {InvalidReason::kNoNormal, "no_normal"},
    {InvalidReason::kScanLineHidden, "scan_line_hidden"},
    {InvalidReason::kTooFewPoints, "too_few_points"},
    {InvalidReason::kShapeUndetermined, "shape_undetermined"},
    {InvalidReason::kOutOfView, "out_of_view"},
    {InvalidReason::kOther, "other"},
}};

// Lengths for people: metres inside, "12.3 mm" here.
std::string mm(double m) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << m * 1e3 << " mm";
  return s.str();
}

std::string deg(double rad) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << rad * 180.0 / M_PI << "°";
  return s.str();
}

std::string count(double n) {
  return std::to_string(static_cast<long>(n));
}

}  // namespace

const char* invalidReasonName(InvalidReason reason) {
  for (const auto& [r, name] : kNames)
    if (r == reason) return name;
  return "unknown";
}

std::optional<InvalidReason> invalidReasonFromName(std::string_view name) {
  for (const auto& [r, n] : kNames)
    if (name == n) return r;
  return std::nullopt;
}

std::ostream& operator<<(std::ostream& out, InvalidReason reason) {
  return out << invalidReasonName(reason);
}

InvalidReason invalidReasonFromFile(std::string_view text) {
  if (text.empty()) return InvalidReason::kNone;
  return invalidReasonFromName(text).value_or(InvalidReason::kOther);
}

std::string describe(InvalidReason reason, const ReasonDetail& d) {
  const std::string at = "artery side not measured at x = " + mm(d.x_m) + ": ";
  switch (reason) {
    case InvalidReason::kNone:
      return "";
    case InvalidReason::kNoPatient:
      return "no patient";
    case InvalidReason::kDegenerateSkeleton:
      return "degenerate skeleton: cannot build the scan frame";
    case InvalidReason::kOriginUncertain:
      return "scan frame uncertain: its origin's standard deviation is " + mm(d.value) + " (trusted from " +
             mm(d.limit) + ")";
    case InvalidReason::kAzimuthUncertain:
      return "scan frame uncertain: the trajectory's azimuth standard deviation is " + deg(d.value) +
             " (trusted from " + deg(d.limit) + ")";
    case InvalidReason::kNeckOccluded:
      return "neck occluded or out of view: " + count(d.value) + " points in the neck cylinder (need " +
             count(d.limit) + ")";
    case InvalidReason::kPoorFit:
      return (std::isnan(d.x_m) ? std::string("poor fit: ") : at) + "residual " + mm(d.value) +
             " RMS (limit " + mm(d.limit) + ")";
    case InvalidReason::kScanPlaneMisses:
      return "artery side not measured: the scan plane misses the measured surface (occluded or out of view)";
    case InvalidReason::kNoSurfaceAt:
      return at + "no surface there (occluded or out of view)";
    case InvalidReason::kMeasurementTooFar:
      return at + "nearest measurement " + mm(d.value) + " away, limit " + mm(d.limit) + " (occluded)";
    case InvalidReason::kNoNormal:
      return "no surface normal at x = " + mm(d.x_m);
    case InvalidReason::kScanLineHidden:
      return "artery side not measured: " + count(d.value) + " points near the scan line (need " +
             count(d.limit) + "; occluded or out of view)";
    case InvalidReason::kTooFewPoints:
      return at + count(d.value) + " points in the fit window (need " + count(d.limit) +
             "; occluded or out of view)";
    case InvalidReason::kShapeUndetermined:
      return at + "the points there do not determine the skin's shape";
    case InvalidReason::kOutOfView:
      return "the scan plane misses the neck";
    case InvalidReason::kOther:
      return "invalid for a reason sonopath does not know (read from a file)";
  }
  return "unknown reason";
}

}  // namespace sonopath::core
