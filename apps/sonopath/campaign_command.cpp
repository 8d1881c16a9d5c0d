#include "campaign_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "campaign_plot.hpp"
#include "cli.hpp"
#include "mpi_session.hpp"
#include "progress_bar.hpp"
#include "simulate_command.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/experiment/campaign_report.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

namespace {

constexpr long kMaxEpisodes = 100000;
constexpr long kMaxJobs = 256;

// This process's episodes (index ≡ rank mod size) on `jobs` threads; outcomes in index order.
std::vector<experiment::EpisodeOutcome> runEpisodes(const experiment::ClosedLoopOptions& base,
                                                    std::uint64_t seed, int episodes, double duration_s,
                                                    int jobs, const MpiSession& mpi) {
  std::vector<int> mine;
  for (int i = mpi.rank(); i < episodes; i += mpi.size()) mine.push_back(i);
  const auto& control = base.config.control;
  std::vector<experiment::EpisodeOutcome> outcomes(mine.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex error_mutex;
  std::exception_ptr error;  // the first episode's error, under error_mutex
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (std::size_t k = next++; k < mine.size(); k = next++) {
      try {
        const auto episode = experiment::drawEpisode(experiment::episodeSeed(seed, mine[k]));
        const auto run = experiment::runClosedLoop(experiment::episodeOptions(base, episode, duration_s));
        outcomes[k] = experiment::episodeOutcome(mine[k], episode, run, control.safety);
        ++done;
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        next = mine.size();
      }
    }
  };
  {
    ProgressBar bar(mpi.rank() == 0 ? "campaign" : "");
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(work);
    // The bar shows rank 0's own episodes.
    while (done.load() < static_cast<int>(mine.size()) && !failed) {
      if (mpi.rank() == 0) bar.update(done.load(), static_cast<int>(mine.size()));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  return outcomes;
}

struct CampaignOptions {
  int episodes = 0, jobs = 1;
  std::uint64_t seed = 1;
  std::optional<double> duration_s;
  std::string out;
  LoopOptions loop;
};

int campaign(const CampaignOptions& c) {
  const MpiSession mpi;
  const int episodes = c.episodes, jobs = c.jobs;
  const std::uint64_t seed = c.seed;
  const double duration_s = c.duration_s.value_or(experiment::kEpisodeDuration_s);
  const std::string& out = c.out;
  checkOutputDirectory(out);  // on every rank: a rank that left alone would wait for it in gather()
  const experiment::ClosedLoopOptions base = c.loop.closedLoop();

  const auto start = std::chrono::steady_clock::now();
  std::vector<experiment::EpisodeOutcome> outcomes;
  try {
    outcomes = runEpisodes(base, seed, episodes, duration_s, jobs, mpi);
  } catch (const std::exception& e) {
    if (mpi.size() == 1) throw;
    std::cerr << "sonopath: rank " << mpi.rank() << ": internal error: " << e.what() << '\n';
    mpi.abort(1);
  }
  // One line per outcome; rank 0 collects every rank's.
  std::string mine;
  for (const auto& o : outcomes) mine += experiment::toJson(o) + '\n';
  const auto texts = mpi.gather(mine);
  if (mpi.rank() != 0) return 0;
  std::vector<experiment::EpisodeOutcome> all;
  for (const auto& text : texts) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);)
      all.push_back(experiment::episodeOutcomeFromJson(line));
  }
  experiment::CampaignTiming timing;
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timing.ranks = mpi.size();
  timing.threads = jobs;
  const nlohmann::json j = experiment::campaignJson(all, seed, duration_s, timing);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.index < b.index; });

  createOutputDirectory(out);
  writeText(fs::path(out) / "campaign.json", j.dump(2) + "\n");
  std::ostringstream title;
  title << "fault campaign: " << episodes << " episodes, seed " << seed << ", "
        << j["failing_episodes"].size() << " failing";
  drawCampaign((fs::path(out) / "campaign.png").string(), all, duration_s, title.str());
  std::cout << "campaign: " << episodes << " episodes of " << duration_s << " s in " << timing.wall_s
            << " s (" << mpi.size() << " rank" << (mpi.size() > 1 ? "s" : "") << " x " << jobs << " thread"
            << (jobs > 1 ? "s" : "") << "); force breaches " << j["force_breaches"].get<long>()
            << ", NaN torques " << j["nan_torques"].get<long>() << ", torque-rate violations "
            << j["torque_rate_violations"].get<long>() << ", completion rate "
            << j["completion_rate"].get<double>() << " (" << j["completed_episodes"].get<int>() << "/"
            << j["reachable_episodes"].get<int>() << " reachable), e-stops " << j["estops"].dump()
            << "; wrote " << out << "/{campaign.json,campaign.png}\n";
  return 0;
}

}  // namespace

Command campaignCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("campaign", "Randomized fault episodes in the closed loop (docs/campaign.md)");
  app->footer(
      "Writes DIR/{campaign.json,campaign.png}. Under mpirun or srun the ranks split the episodes; the "
      "figures "
      "depend on the seed alone.");
  auto c = std::make_shared<CampaignOptions>();
  app->add_option("--episodes", c->episodes, "how many")->required()->check(CLI::Range(1L, kMaxEpisodes));
  app->add_option("--out", c->out, "the output directory")->required()->type_name("DIR");
  addSeedOption(*app, "--seed", c->seed, "the campaign's seed: every episode's follows from it");
  addDurationOption(*app, c->duration_s,
                    "each episode's length in seconds (default: " +
                        std::to_string(static_cast<int>(experiment::kEpisodeDuration_s)) + ")");
  app->add_option("--jobs", c->jobs, "threads per process")
      ->check(CLI::Range(1L, kMaxJobs))
      ->capture_default_str();
  c->loop.addTo(*app);
  return {app, [c] { return campaign(*c); }};
}

}  // namespace sonopath::apps
