#include "patient_selector.hpp"

#include <gtest/gtest.h>

using namespace sonopath::perception;

namespace {
Body personAt(int id, const Eigen::Vector3d& neck) {
  Body b;
  b.id = id;
  b.joints_m.fill(neck);
  b.joint(JointId::kHandLeft) = neck + Eigen::Vector3d(0.1, 0.3, 0);
  return b;
}
}  // namespace

TEST(PatientSelector, DefaultsToTheNeckNearestTheOpticalAxis) {
  const std::vector<Body> bodies = {personAt(5, {0.5, 0.0, 1.2}), personAt(6, {0.02, -0.05, 0.9})};
  const auto roles = selectPatient(bodies, std::nullopt, PerceptionConfig{});
  ASSERT_TRUE(roles.patient);
  EXPECT_EQ(*roles.patient, 1u);
  ASSERT_EQ(roles.others.size(), 1u);
  EXPECT_EQ(roles.others[0], 0u);
  const auto hands = otherHands(bodies, roles);
  EXPECT_EQ(hands.size(), kHandJoints.size());
  EXPECT_NEAR(hands[0].y(), 0.3, 1e-12);  // body 5's HAND_LEFT
}

TEST(PatientSelector, ConfiguredRegionAndBodyId) {
  const std::vector<Body> bodies = {personAt(5, {0.5, 0.0, 1.2}), personAt(6, {0.02, -0.05, 0.9})};
  PerceptionConfig c;
  c.scan_region_m = Eigen::Vector3d(0.45, 0, 1.2);
  EXPECT_EQ(*selectPatient(bodies, std::nullopt, c).patient, 0u);
  EXPECT_EQ(*selectPatient(bodies, 6, c).patient, 1u);            // the id wins over the region
  EXPECT_FALSE(selectPatient(bodies, 7, c).patient.has_value());  // absent id: no patient, never a guess
  EXPECT_EQ(selectPatient(bodies, 7, c).others.size(), 2u);
  EXPECT_FALSE(selectPatient({}, std::nullopt, c).patient.has_value());
}
