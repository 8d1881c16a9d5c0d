#pragma once
// Why a perception frame gives no trajectory: a code and the numbers beside it, so that the per-frame path
// builds no string and a summary counts reasons, not one entry per millimetre value. describe() writes the
// sentence for people; invalidReasonName() the stable key of trajectory.json and summary.json.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace sonopath::core {

enum class InvalidReason : std::uint8_t {
  kNone,
  kNoPatient,           // no body chosen as the patient
  kDegenerateSkeleton,  // the joints give no scan frame (HEAD on NECK, facing along the spine)
  kOriginUncertain,     // value: the scan frame origin's standard deviation (m), limit: the largest trusted
  kAzimuthUncertain,    // value: the trajectory azimuth's standard deviation (rad), limit: the largest
  kNeckOccluded,        // value: points in the neck cylinder, limit: the fewest accepted
  kPoorFit,             // value: the fit's RMS residual (m), limit: the largest accepted; x_m where (fast)
  kScanPlaneMisses,     // reference: the scan plane cuts no measured surface
  kNoSurfaceAt,         // reference: no surface crossing at x_m
  kMeasurementTooFar,   // value: distance (m) from the trajectory point at x_m to the nearest measurement
  kNoNormal,            // reference: no surface normal at x_m
  kScanLineHidden,      // fast: value points near the scan line, limit the fewest accepted
  kTooFewPoints,        // fast: value points in the fit window at x_m, limit the fewest accepted
  kShapeUndetermined,   // fast: the points at x_m do not determine the skin's shape
  kOutOfView,           // ground truth: the scan plane misses the neck
  kOther,               // read from a file that gives a reason sonopath does not know
};

// The numbers a reason refers to; NaN where it has none (see the enum for what each holds).
struct ReasonDetail {
  double x_m = std::numeric_limits<double>::quiet_NaN();
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
};

// "none", "no_patient", "neck_occluded", …: lowercase, stable.
const char* invalidReasonName(InvalidReason reason);
std::optional<InvalidReason> invalidReasonFromName(std::string_view name);
// As a file gives it: a name, "" for none (older files), any other text kOther.
InvalidReason invalidReasonFromFile(std::string_view text);
// The sentence, e.g. "artery side not measured at x = 12.0 mm: nearest measurement 26.1 mm away, limit
// 25.0 mm (occluded)"; empty for kNone.
std::string describe(InvalidReason reason, const ReasonDetail& detail = {});
std::ostream& operator<<(std::ostream& out, InvalidReason reason);  // its name

}  // namespace sonopath::core
