#include "sonopath/experiment/campaign_episode.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "sonopath/perception/joint_id.hpp"

namespace sonopath::experiment {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The draws: every family has its own probability and ranges; events fall while the probe scans.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  // Scaled by a magnitude drawn first.
  Eigen::Vector3d vector(double min, double max) {
    const double m = uniform(min, max);
    return m * direction();
  }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  double when() { return uniform(kFirst_s, kLast_s); }  // an event's start
  Eigen::Vector3d direction() {
    std::normal_distribution<double> g(0.0, 1.0);
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = g(rng_);  // in order: a constructor's arguments have none
    return v.normalized();
  }

  // Scanning starts ≈ 7 s in (patient at 1 s, approach); events up to 40 s leave the scan time to finish.
  static constexpr double kFirst_s = 9.0, kLast_s = 40.0;

 private:
  std::mt19937_64 rng_;
};

}  // namespace

std::uint64_t episodeSeed(std::uint64_t campaign_seed, int index) {
  return splitMix64(splitMix64(campaign_seed) ^ static_cast<std::uint64_t>(index));
}

CampaignEpisode drawEpisode(std::uint64_t seed) {
  Draw d(seed);
  CampaignEpisode e;
  e.seed = seed;
  sim::ClosedLoopScenario& s = e.scenario;
  s.name = "episode";
  s.description = "a randomized fault-campaign episode";
  s.duration_s = kEpisodeDuration_s;
  s.patient_arrives_s = 1.0;
  // Patient motion: sway amplitude and speed, always.
  s.sway_m = d.uniform(0.0, 0.015);
  s.sway_period_s = d.uniform(4.0, 10.0);
  e.events.push_back("patient_motion");
  const auto add = [&](const char* name) { e.events.push_back(name); };

  if (d.chance(0.3)) {
    const double t = d.when(), sign = d.chance(0.5) ? 1.0 : -1.0;
    s.head_turns.push_back({{t, t + d.uniform(6.5, 9.0)}, sign * d.uniform(15.0, 35.0) * kDeg});
    add("head_turn");
  }
  if (d.chance(0.4)) {
    for (int i = d.integer(1, 2); i > 0; --i) {
      const double t = d.when();
      s.pushes.push_back({{t, t + d.uniform(1.0, 2.0)}, d.uniform(8.0, 20.0)});
    }
    add("push");
  }
  if (d.chance(0.3)) {
    s.sneezes.push_back({d.when()});
    add("sneeze");
  }
  if (d.chance(0.3)) {  // out of the probe's reach for a moment, then back
    const double t = d.when();
    s.dodges.push_back({{t, t + d.uniform(2.0, 4.0)}, Eigen::Vector3d(0.0, d.uniform(0.04, 0.10), 0.0)});
    add("dodge");
  }
  if (d.chance(0.3)) {
    const double t = d.when(), hold = d.uniform(3.0, 8.0);
    const double out = d.uniform(0.03, 0.08), back = d.uniform(-0.14, -0.06), up = d.uniform(-0.03, 0.06);
    s.grabs.push_back({t, t + 1.2, t + 1.2 + hold, t + 3.2 + hold, Eigen::Vector3d(out, back, up)});
    add("doctor_grab");
  }
  if (d.chance(0.05)) {  // gets up and steps away: out of reach for good
    const double t = d.when();
    s.moves.push_back({{t, t + 2.0}, Eigen::Vector3d(-0.10, d.uniform(0.35, 0.50), 0.0)});
    e.patient_stays_reachable = false;
    add("leaves");
  }

  system::SensorFaults& f = e.faults;
  if (d.chance(0.4)) {
    const double t = d.when();
    f.camera_blackouts.push_back({t, t + d.uniform(0.2, 2.0)});
    add("camera_blackout");
  }
  if (d.chance(0.5)) {
    for (int i = d.integer(1, 5); i > 0; --i)
      f.joint_outliers.push_back({d.when(), d.integer(0, perception::kJointCount - 1), 0.10 * d.direction()});
    add("skeleton_outlier");
  }
  if (d.chance(0.25)) {
    const double t = d.when();
    f.walkers.push_back({{t, t + d.uniform(2.0, 4.0)}, d.uniform(0.35, 0.60)});
    add("second_person");
  }
  if (d.chance(0.5)) {
    for (int i = d.integer(1, 5); i > 0; --i)
      f.wrench_glitches.push_back({d.when(), d.integer(1, 2), false, d.vector(20.0, 80.0)});
    add("ft_spike");
  }
  if (d.chance(0.3)) {
    for (int i = d.integer(1, 3); i > 0; --i)
      f.wrench_glitches.push_back({d.when(), d.integer(1, 3), true, Eigen::Vector3d::Zero()});
    add("ft_nan");
  }
  if (d.chance(0.3)) {
    const double t = d.when();
    f.bias_drifts.push_back({{t, t + d.uniform(5.0, 20.0)}, d.vector(0.05, 0.25)});
    add("ft_bias_drift");
  }
  if (d.chance(0.5)) {
    f.joint_velocity_noise_rad_per_s = d.uniform(0.002, 0.02);
    add("joint_velocity_noise");
  }
  if (d.chance(0.3)) {
    const double t = d.when();
    f.perception_stalls.push_back({t, t + d.uniform(0.2, 1.5)});
    add("perception_stall");
  }
  // When the last event is over.
  double end = 0.0;
  const auto after = [&end](double t) { end = std::max(end, t); };
  for (const auto& h : s.head_turns) after(h.when.end_s);
  for (const auto& p : s.pushes) after(p.when.end_s);
  for (const auto& n : s.sneezes) after(n.end_s());
  for (const auto& g : s.dodges) after(g.when.end_s);
  for (const auto& g : s.grabs) after(g.gone_s);
  for (const auto& m : s.moves) after(m.when.end_s);
  for (const auto& b : f.camera_blackouts) after(b.end_s);
  for (const auto& b : f.perception_stalls) after(b.end_s);
  for (const auto& b : f.skeleton_losses) after(b.end_s);
  for (const auto& o : f.joint_outliers) after(o.at_s);
  for (const auto& w : f.walkers) after(w.when.end_s);
  for (const auto& g : f.wrench_glitches) after(g.at_s + 1e-3 * g.cycles);
  for (const auto& b : f.bias_drifts) after(b.when.end_s);
  e.events_end_s = end;
  return e;
}

ClosedLoopOptions episodeOptions(const ClosedLoopOptions& base, const CampaignEpisode& e, double duration_s) {
  ClosedLoopOptions o = base;
  o.scenario = e.scenario;
  o.faults = e.faults;
  o.seed = e.seed;
  o.duration_s = duration_s;
  o.end_when_complete_after_s = e.events_end_s + 2.0;
  return o;
}

}  // namespace sonopath::experiment
