#include "sonopath/experiment/campaign_episode.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace sonopath;

TEST(CampaignEpisode, ASeedIsOneEpisodeAlways) {
  const auto a = experiment::drawEpisode(42), b = experiment::drawEpisode(42);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.scenario.sway_m, b.scenario.sway_m);
  ASSERT_EQ(a.faults.wrench_glitches.size(), b.faults.wrench_glitches.size());
  for (std::size_t i = 0; i < a.faults.wrench_glitches.size(); ++i)
    EXPECT_EQ(a.faults.wrench_glitches[i].force_N, b.faults.wrench_glitches[i].force_N);
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 1000; ++i) seeds.insert(experiment::episodeSeed(1, i));
  seeds.insert(experiment::episodeSeed(2, 0));
  EXPECT_EQ(seeds.size(), 1001u);
}

// Over many draws each family comes up at its probability (docs/campaign.md's table; within 5σ of a
// binomial), every event starts inside the scan's window, and only `leaves` makes an episode unreachable.
TEST(CampaignEpisode, FamiliesComeAtTheirRatesInsideTheWindow) {
  const std::map<std::string, double> p = {{"patient_motion", 1.0},
                                           {"head_turn", 0.3},
                                           {"push", 0.4},
                                           {"sneeze", 0.3},
                                           {"dodge", 0.3},
                                           {"doctor_grab", 0.3},
                                           {"leaves", 0.05},
                                           {"camera_blackout", 0.4},
                                           {"skeleton_outlier", 0.5},
                                           {"second_person", 0.25},
                                           {"ft_spike", 0.5},
                                           {"ft_nan", 0.3},
                                           {"ft_bias_drift", 0.3},
                                           {"joint_velocity_noise", 0.5},
                                           {"perception_stall", 0.3}};
  std::map<std::string, int> count;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    const auto e = experiment::drawEpisode(experiment::episodeSeed(9, i));
    for (const auto& name : e.events) {
      ASSERT_TRUE(p.count(name)) << name;
      ++count[name];
    }
    const bool leaves = std::find(e.events.begin(), e.events.end(), "leaves") != e.events.end();
    EXPECT_EQ(e.patient_stays_reachable, !leaves);
    const auto inside = [](double t) { return t >= 9.0 && t <= 40.0; };
    for (const auto& g : e.scenario.grabs) EXPECT_TRUE(inside(g.approach_s));
    for (const auto& b : e.faults.camera_blackouts) {
      EXPECT_TRUE(inside(b.start_s));
      EXPECT_LE(b.end_s - b.start_s, 2.0);
    }
    for (const auto& g : e.faults.wrench_glitches) {
      EXPECT_TRUE(inside(g.at_s));
      EXPECT_GE(g.cycles, 1);
      EXPECT_LE(g.cycles, 3);
    }
    for (const auto& o : e.faults.joint_outliers) EXPECT_NEAR(o.offset_m.norm(), 0.10, 1e-12);
  }
  for (const auto& [name, prob] : p) {
    const double sigma = std::sqrt(n * prob * (1 - prob));
    EXPECT_NEAR(count[name], n * prob, 5 * sigma + 1e-9) << name;
  }
}

// What an episode runs: its people, faults and seed, ending 2 s after its last event once the scan is done.
TEST(CampaignEpisode, OptionsEndTwoSecondsAfterTheLastEvent) {
  for (int i = 0; i < 200; ++i) {
    const auto e = experiment::drawEpisode(experiment::episodeSeed(4, i));
    for (const auto& g : e.scenario.grabs) EXPECT_GE(e.events_end_s, g.gone_s);
    for (const auto& p : e.scenario.pushes) EXPECT_GE(e.events_end_s, p.when.end_s);
    for (const auto& b : e.faults.bias_drifts) EXPECT_GE(e.events_end_s, b.when.end_s);
    for (const auto& w : e.faults.walkers) EXPECT_GE(e.events_end_s, w.when.end_s);
    experiment::ClosedLoopOptions base;
    base.data_dir = "data";
    const auto o = experiment::episodeOptions(base, e, 75.0);
    EXPECT_EQ(o.data_dir, "data");
    EXPECT_EQ(o.seed, e.seed);
    EXPECT_DOUBLE_EQ(o.duration_s, 75.0);
    ASSERT_TRUE(o.end_when_complete_after_s.has_value());
    EXPECT_DOUBLE_EQ(*o.end_when_complete_after_s, e.events_end_s + 2.0);
    EXPECT_EQ(o.faults.wrench_glitches.size(), e.faults.wrench_glitches.size());
    EXPECT_EQ(o.scenario.grabs.size(), e.scenario.grabs.size());
  }
}
