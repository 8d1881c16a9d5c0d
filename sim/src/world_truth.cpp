#include "sonopath/sim/world_truth.hpp"

namespace sonopath::sim {

void addTruth(system::CycleLog& c, const ScanWorld& world, const ProbeDisturbance& disturbance) {
  const auto& truth = world.truth();
  c.touching = truth.contact.touching;
  c.contact_force_N = truth.contact.force_on_probe_N.norm();
  c.grabbed = disturbance.grabbed;
  c.grip_gap_m = disturbance.grabbed ? (disturbance.grip_target_m - world.gripPoint()).norm() : 0.0;
}

}  // namespace sonopath::sim
