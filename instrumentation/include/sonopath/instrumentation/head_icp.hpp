#pragma once
// The head registration's reference, for tests and benchmarks only: PCL's IterativeClosestPointWithNormals
// (point-to-plane), against which HeadTracker's own registration is tested (perception/head_tracker.hpp).

#include <optional>

#include "head_tracker.hpp"

namespace sonopath::instrumentation {

// `moving` onto `fixed`, thinned as HeadTracker thins them, each point's normal from its cloud's points
// within the same radius, started from `guess`.
std::optional<perception::HeadRegistration> registerHeadIcp(const perception::Cloud& moving,
                                                            const perception::Cloud& fixed,
                                                            const perception::PerceptionConfig& config,
                                                            const perception::HeadRegistration& guess = {});

}  // namespace sonopath::instrumentation
