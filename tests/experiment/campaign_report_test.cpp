#include "sonopath/experiment/campaign_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

using namespace sonopath;

namespace {

experiment::ClosedLoopRun run(double peak_force_N, int cycles_over, bool stop, bool complete) {
  experiment::ClosedLoopRun r;
  for (int k = 0; k < 2000; ++k) {
    system::CycleLog c;
    c.t_s = k * 1e-3;
    c.mode = k < 1000 ? navigation::Mode::kRecovery : navigation::Mode::kScanning;
    c.contact_force_N = k >= 1500 && k < 1500 + cycles_over ? peak_force_N : 10.0;
    c.stopped = stop && k >= 1900;
    if (c.stopped) c.stop_reason = control::StopReason::kNonFiniteInput;
    c.progress_complete = complete && k >= 1800;
    r.cycles.push_back(c);
  }
  return r;
}

}  // namespace

// A breach is a true force over the limit that outlasts what the wrench guard may hold (3 + 1 cycles here).
TEST(CampaignReport, ABreachIsAForceOverTheLimitBeyondTheGuardsHold) {
  experiment::CampaignEpisode e;
  e.seed = 5;
  e.events = {"patient_motion", "push"};
  EXPECT_EQ(
      experiment::episodeOutcome(0, e, run(35.0, 4, false, true), control::SafetyLimits{}).force_breaches, 0);
  EXPECT_EQ(
      experiment::episodeOutcome(0, e, run(35.0, 5, false, true), control::SafetyLimits{}).force_breaches, 1);
  EXPECT_EQ(
      experiment::episodeOutcome(0, e, run(29.0, 50, false, true), control::SafetyLimits{}).force_breaches,
      0);
  const auto o = experiment::episodeOutcome(2, e, run(12.0, 0, true, false), control::SafetyLimits{});
  EXPECT_EQ(o.estop, "non_finite_input");
  EXPECT_DOUBLE_EQ(o.estop_at_s.value(), 1.9);
  EXPECT_FALSE(o.completed);
  EXPECT_EQ(o.failures(), (std::vector<std::string>{"estop", "incomplete"}));
  ASSERT_EQ(o.modes.size(), 2u);
  EXPECT_EQ(o.modes[1].mode, navigation::Mode::kScanning);
}

TEST(CampaignReport, OutcomesTravelAsJsonUnchanged) {
  experiment::CampaignEpisode e;
  e.seed = 18446744073709551557ULL;  // above 2^63: a seed is unsigned
  e.events = {"patient_motion", "ft_nan"};
  e.patient_stays_reachable = false;
  const auto o = experiment::episodeOutcome(7, e, run(31.0, 9, true, false), control::SafetyLimits{});
  const auto back = experiment::episodeOutcomeFromJson(experiment::toJson(o));
  EXPECT_EQ(experiment::toJson(back), experiment::toJson(o));
  EXPECT_EQ(back.seed, e.seed);
  EXPECT_THROW(experiment::episodeOutcomeFromJson("{\"index\": 1}"), std::runtime_error);
}

// The merged figures: completion over the reachable episodes only, failing episodes with their replay, and
// the same JSON whatever order the outcomes arrive in, but for the timing.
TEST(CampaignReport, CampaignJsonMergesInAnyOrder) {
  std::vector<experiment::EpisodeOutcome> outcomes;
  for (int i = 0; i < 4; ++i) {
    experiment::CampaignEpisode e;
    e.seed = 100 + i;
    e.events = {"patient_motion"};
    e.patient_stays_reachable = i != 3;
    outcomes.push_back(
        experiment::episodeOutcome(i, e, run(12.0 + i, 1, false, i != 1), control::SafetyLimits{}));
  }
  const auto a = experiment::campaignJson(outcomes, 1, 60.0, {10.0, 2, 1});
  std::reverse(outcomes.begin(), outcomes.end());
  auto b = experiment::campaignJson(outcomes, 1, 60.0, {20.0, 1, 2});
  EXPECT_EQ(a["reachable_episodes"], 3);
  EXPECT_EQ(a["completed_episodes"], 2);
  EXPECT_DOUBLE_EQ(a["completion_rate"].get<double>(), 2.0 / 3.0);
  EXPECT_EQ(a["force_breaches"], 0);
  EXPECT_DOUBLE_EQ(a["max_contact_force_N"]["max"].get<double>(), 15.0);
  ASSERT_EQ(a["failing_episodes"].size(), 1u);
  EXPECT_EQ(a["failing_episodes"][0]["seed"], 101);
  EXPECT_EQ(a["failing_episodes"][0]["replay"],
            "sonopath simulate --episode-seed 101 --duration 60 --out DIR");
  EXPECT_NE(a["timing"], b["timing"]);
  auto a2 = a;
  a2.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a2, b);
}
