#pragma once
// The faults a live run injects, each a window on the controller's clock (RobotState::time_s): the camera
// delivers nothing, the perception thread sleeps, or the skeletons vanish from the frames.

#include <string>
#include <vector>

#include "sonopath/core/error.hpp"

namespace sonopath::live {

enum class FaultKind { kCameraBlackout, kPerceptionStall, kSkeletonLoss };
const char* faultName(FaultKind kind) noexcept;

struct FaultWindow {
  FaultKind kind = FaultKind::kCameraBlackout;
  double start_s = 0.0, duration_s = 0.0;
  double end_s() const noexcept { return start_s + duration_s; }
  bool contains(double t_s) const noexcept { return t_s >= start_s && t_s < end_s(); }
};

// "START:DURATION" in seconds, both finite, START ≥ 0, DURATION > 0. Throws UsageError naming
// `option` and the text.
FaultWindow parseFaultWindow(FaultKind kind, const std::string& text, const std::string& option);

struct FaultSchedule {
  std::vector<FaultWindow> windows;
  bool active(FaultKind kind, double t_s) const noexcept;
  // The end of the window of `kind` that contains t_s, or t_s when none does.
  double activeUntil(FaultKind kind, double t_s) const noexcept;
};

}  // namespace sonopath::live
