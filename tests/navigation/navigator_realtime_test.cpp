// Navigator::step runs inside the 1 kHz control cycle: after construction it must not touch the heap.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "clinic_world.hpp"
#include "sonopath/instrumentation/allocation_counter.hpp"

using namespace sonopath;

TEST(AllocationCounter, SeesEveryKindOfAllocation) {
  instrumentation::CountAllocations count;
  auto v = std::make_unique<std::vector<int>>(100);
  Eigen::VectorXd x(50);
  x.setZero();
  EXPECT_GE(count.count(), 3);
}

TEST(NavigatorRealtime, NoHeapAllocationInOneHundredThousandCycles) {
  // The signals of a restless session, recorded first (the recording allocates), replayed while counting.
  testsupport::ClinicScript script;
  script.duration_s = 100.0;
  script.push_speed_m_per_s = [](double t) { return t > 30.0 && t < 31.5 ? 0.05 : 0.0; };
  script.hand_carries_probe_by = [](double t) -> std::optional<Eigen::Vector3d> {
    if (t < 50.0 || t > 58.0) return std::nullopt;
    return Eigen::Vector3d(-0.1, 0, 0);
  };
  script.head_angle_rad = [](double t) { return t > 70.0 ? 0.6 * std::min(1.0, t - 70.0) : 0.0; };
  script.camera_on = [](double t) { return t < 80.0 || t > 81.0; };  // a second without camera: waiting
  testsupport::ClinicWorld world;
  const auto records = world.run(script);
  ASSERT_EQ(records.size(), 100000u);
  const auto& updates = world.deliveries();

  auto nav = std::make_unique<navigation::Navigator>(navigation::NavigationParams{});
  std::vector<navigation::NavigationOutput> replay;
  replay.reserve(records.size());
  {
    instrumentation::CountAllocations count;
    long refused = 0;
    for (const auto& r : records) {
      refused += nav->step(r.in, r.update < 0 ? nullptr : &updates[static_cast<std::size_t>(r.update)]) !=
                 navigation::NavigationStatus::kOk;
      replay.push_back(nav->output());
    }
    EXPECT_EQ(count.count(), 0);
    EXPECT_EQ(refused, 0);
  }
  // The replay is the recording, cycle for cycle (deterministic), and it went through all four modes.
  bool seen[4] = {};
  for (std::size_t k = 0; k < records.size(); ++k) {
    ASSERT_EQ(replay[k].mode, records[k].out.mode) << k;
    ASSERT_EQ(replay[k].desired.position_m, records[k].out.desired.position_m) << k;
    seen[static_cast<int>(replay[k].mode)] = true;
  }
  for (auto m : {navigation::Mode::kWaiting, navigation::Mode::kRecovery, navigation::Mode::kScanning,
                 navigation::Mode::kHumanGuided})
    EXPECT_TRUE(seen[static_cast<int>(m)]) << navigation::modeName(m);
}
