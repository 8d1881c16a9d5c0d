#include "live_recorder.hpp"

#include "cli.hpp"

namespace sonopath::apps {

namespace fs = std::filesystem;

LiveRecorder::LiveRecorder(const fs::path& dir, Halves halves, const live::LiveOptions& options,
                           const control::SafetyLimits& limits, double control_rate_hz,
                           std::size_t timeline_capacity)
    : dir_(dir), tally_(options, limits, control_rate_hz), timeline_(halves.cycles ? timeline_capacity : 2) {
  for (fs::path p = fs::absolute(dir); !p.empty() && !fs::exists(p); p = p.parent_path()) created_dir_ = p;
  try {
    createOutputDirectory(dir);
    if (halves.cycles) cycles_ = std::make_unique<system::CycleCsvWriter>(created("log.csv"));
    if (halves.frames) {
      frames_ = std::make_unique<system::FrameCsvWriter>(created("frames.csv"));
      trajectories_ = std::make_unique<perception::TrajectoryJsonWriter>(created("trajectory.json"));
    }
  } catch (...) {
    discard();
    throw;
  }
}

// A run that recorded something and then failed keeps what it has (its log is how the failure is read).
LiveRecorder::~LiveRecorder() {
  if (closed_) return;
  if (recorded_ == 0) {
    discard();
    return;
  }
  try {
    close();
  } catch (...) {  // the run's own error is what is reported
  }
}

std::string LiveRecorder::created(const char* name) {
  created_files_.push_back(dir_ / name);
  return created_files_.back().string();
}

void LiveRecorder::discard() noexcept {
  cycles_.reset(), frames_.reset(), trajectories_.reset();
  std::error_code ec;
  for (const auto& f : created_files_) fs::remove(f, ec);
  if (created_dir_) fs::remove_all(*created_dir_, ec);
}

void LiveRecorder::cycle(const live::LiveCycleRecord& r) {
  cycles_->write(r.log);
  cycles_->checkWrites();
  tally_.cycle(r);
  timeline_.add(r.log);
  recorded_.fetch_add(1, std::memory_order_relaxed);
}

void LiveRecorder::frame(const live::LiveFrame& f, const core::ScanTrajectory& trajectory) {
  frames_->write(f.log);
  trajectories_->write(trajectory);
  frames_->checkWrites();
  trajectories_->checkWrites();
  tally_.frame(f);
  recorded_.fetch_add(1, std::memory_order_relaxed);
}

void LiveRecorder::close() {
  if (cycles_) cycles_->close();
  if (frames_) frames_->close(), trajectories_->close();
  closed_ = true;
}

}  // namespace sonopath::apps
