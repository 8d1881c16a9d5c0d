#include "sonopath/live/fault_schedule.hpp"

#include <cmath>

#include "sonopath/core/error.hpp"

namespace sonopath::live {

const char* faultName(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::kCameraBlackout:
      return "camera_blackout";
    case FaultKind::kPerceptionStall:
      return "perception_stall";
    case FaultKind::kSkeletonLoss:
      return "skeleton_loss";
  }
  return "unknown";
}

FaultWindow parseFaultWindow(FaultKind kind, const std::string& text, const std::string& option) {
  const auto fail = [&] {
    throw UsageError(option + " '" + text +
                     "': expected START:DURATION in seconds (START >= 0, DURATION > 0)");
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) fail();
  const auto number = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      fail();
    }
    if (used != s.size() || !std::isfinite(v)) fail();
    return v;
  };
  FaultWindow w;
  w.kind = kind;
  w.start_s = number(text.substr(0, colon));
  w.duration_s = number(text.substr(colon + 1));
  if (w.start_s < 0.0 || w.duration_s <= 0.0) fail();
  return w;
}

bool FaultSchedule::active(FaultKind kind, double t_s) const noexcept {
  for (const auto& w : windows)
    if (w.kind == kind && w.contains(t_s)) return true;
  return false;
}

double FaultSchedule::activeUntil(FaultKind kind, double t_s) const noexcept {
  double until = t_s;
  for (const auto& w : windows)
    if (w.kind == kind && w.contains(t_s)) until = std::max(until, w.end_s());
  return until;
}

}  // namespace sonopath::live
