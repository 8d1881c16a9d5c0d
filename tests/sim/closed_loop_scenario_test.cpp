#include "sonopath/sim/closed_loop_scenario.hpp"

#include <gtest/gtest.h>

#include "scan_world_fixture.hpp"

using namespace sonopath;

namespace {

sim::PeoplePose patientAt(double offset_y_m) {
  sim::PeoplePose p;
  p.doctor_present = false;
  p.patient_offset_m.y() = offset_y_m;
  return p;
}

}  // namespace

// A patient pushes a probe that touches them: a push that begins with the probe 5 mm from the skin acts, and
// keeps acting when the probe is then 22 cm away (the hand follows it); one that begins with the probe 22 cm
// away does nothing, as when the doctor holds the probe away from the neck.
TEST(ClosedLoopScript, APushActsOnlyIfItBeginsWithTheProbeAtTheNeck) {
  testsupport::ScanWorldFixture f;
  const core::JointVector q = f.probeAtNeck(0.22);
  const sim::PeoplePose near = patientAt(-0.215), far = patientAt(0.0);
  sim::ClosedLoopScenario s;
  s.breathes = false;
  s.sway_m = 0.0;
  s.pushes = {{{1.0, 2.0}, 10.0}, {{3.0, 4.0}, 10.0}};
  sim::ClosedLoopScript script(s);
  sim::PeoplePose people;
  sim::ProbeDisturbance d;

  f.world.reset(q, near);
  ASSERT_FALSE(f.world.truth().contact.touching);
  script.at(1.01, f.world, people, d);
  EXPECT_GT(d.push_N.norm(), 0.0);
  const Eigen::Vector3d beam = f.world.truth().tcp.linear().col(2);
  EXPECT_GT(-d.push_N.dot(beam), 0.99 * d.push_N.norm());  // back along the beam
  f.world.reset(q, far);
  script.at(1.5, f.world, people, d);
  EXPECT_NEAR(d.push_N.norm(), 10.0, 0.5);  // at its peak, the probe away by now

  script.at(3.01, f.world, people, d);  // begins with the probe 22 cm off the skin
  EXPECT_TRUE(d.push_N.isZero());
  f.world.reset(q, near);
  script.at(3.5, f.world, people, d);  // and stays off when the probe comes near
  EXPECT_TRUE(d.push_N.isZero());
}
