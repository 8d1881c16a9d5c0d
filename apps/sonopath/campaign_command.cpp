#include "campaign_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "campaign_plot.hpp"
#include "cli.hpp"
#include "mpi_session.hpp"
#include "progress_bar.hpp"
#include "simulate_command.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/sim/campaign_report.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

namespace {

constexpr long kMaxEpisodes = 100000;
constexpr long kMaxJobs = 256;

// This process's episodes (index ≡ rank mod size) on `jobs` threads; outcomes in index order.
std::vector<sim::EpisodeOutcome> runEpisodes(const sim::ClosedLoopOptions& base, std::uint64_t seed,
                                             int episodes, double duration_s, int jobs,
                                             const MpiSession& mpi) {
  std::vector<int> mine;
  for (int i = mpi.rank(); i < episodes; i += mpi.size()) mine.push_back(i);
  const auto control = control::ControllerParams::fromConfig(base.config);
  std::vector<sim::EpisodeOutcome> outcomes(mine.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex error_mutex;
  std::exception_ptr error;  // the first episode's error, under error_mutex
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (std::size_t k = next++; k < mine.size(); k = next++) {
      try {
        const auto episode = sim::drawEpisode(sim::episodeSeed(seed, mine[k]));
        const auto run = sim::runClosedLoop(sim::episodeOptions(base, episode, duration_s));
        outcomes[k] = sim::episodeOutcome(mine[k], episode, run, control.safety);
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

}  // namespace

int campaignCommand(int argc, char** argv) {
  const MpiSession mpi;
  const Args args(argc, argv, 2,
                  {"episodes", "seed", "out", "duration", "jobs", "config", "set", "calibration"});
  if (!args.positional.empty()) throw UsageError("campaign takes no positional arguments");
  const long episodes = toInteger(args.need("episodes"), "--episodes");
  if (episodes < 1 || episodes > kMaxEpisodes)
    throw UsageError("--episodes must be in [1, " + std::to_string(kMaxEpisodes) + "], got " +
                     std::to_string(episodes));
  const std::uint64_t seed = args.get("seed") ? toSeed(*args.get("seed"), "--seed") : 1;
  const double duration_s =
      args.get("duration") ? toDuration(*args.get("duration"), "--duration") : sim::kEpisodeDuration_s;
  const long jobs = args.get("jobs") ? toInteger(*args.get("jobs"), "--jobs") : 1;
  if (jobs < 1 || jobs > kMaxJobs)
    throw UsageError("--jobs must be in [1, " + std::to_string(kMaxJobs) + "], got " + std::to_string(jobs));
  const std::string out = args.need("out");
  checkOutputDirectory(out);  // on every rank: a rank that left alone would wait for it in gather()
  const sim::ClosedLoopOptions base = closedLoopOptions(args);

  const auto start = std::chrono::steady_clock::now();
  std::vector<sim::EpisodeOutcome> outcomes;
  try {
    outcomes = runEpisodes(base, seed, static_cast<int>(episodes), duration_s, static_cast<int>(jobs), mpi);
  } catch (const std::exception& e) {
    if (mpi.size() == 1) throw;
    std::cerr << "sonopath: rank " << mpi.rank() << ": internal error: " << e.what() << '\n';
    mpi.abort(1);
  }
  // One line per outcome; rank 0 collects every rank's.
  std::string mine;
  for (const auto& o : outcomes) mine += sim::toJson(o) + '\n';
  const auto texts = mpi.gather(mine);
  if (mpi.rank() != 0) return 0;
  std::vector<sim::EpisodeOutcome> all;
  for (const auto& text : texts) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) all.push_back(sim::episodeOutcomeFromJson(line));
  }
  sim::CampaignTiming timing;
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timing.ranks = mpi.size();
  timing.threads = static_cast<int>(jobs);
  const std::string json = sim::campaignJson(all, seed, duration_s, timing);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.index < b.index; });

  createOutputDirectory(out);
  writeText(fs::path(out) / "campaign.json", json);
  const auto j = nlohmann::json::parse(json);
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

}  // namespace sonopath::apps
