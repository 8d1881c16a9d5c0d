#pragma once
// The files of `live`, `perceive` and `control`, written while the run goes on (live::RecordSink): each
// control cycle to log.csv, each processed frame to frames.csv and trajectory.json, both into the summary's
// LiveTally, the cycles into the timeline's TimelineSamples — so that a run of hours keeps its memory flat
// and loses no record. A write that fails throws InputError naming the file (the run then ends). A run that
// that fails before its first record is discarded — what the recorder created goes, so that bad input leaves
// nothing written; one that fails later keeps its files, closed as far as they go.

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "sonopath/live/live_report.hpp"
#include "sonopath/live/record_sink.hpp"
#include "sonopath/live/timeline_samples.hpp"
#include "sonopath/perception_io/trajectory_json_writer.hpp"
#include "sonopath/system/log_files.hpp"

namespace sonopath::apps {

class LiveRecorder : public live::RecordSink {
 public:
  struct Halves {
    bool cycles = true;  // log.csv: the run has a robot
    bool frames = true;  // frames.csv and trajectory.json: the run has a camera
  };
  // Opens the files in `dir` (making it); `options` must outlive the recorder.
  LiveRecorder(const std::filesystem::path& dir, Halves halves, const live::LiveOptions& options,
               const control::SafetyLimits& limits, double control_rate_hz,
               std::size_t timeline_capacity = 65536);
  ~LiveRecorder() override;

  void cycle(const live::LiveCycleRecord& r) override;
  void frame(const live::LiveFrame& f, const core::ScanTrajectory& trajectory) override;
  void close();  // after the run; throws InputError when a write failed

  const live::LiveTally& tally() const { return tally_; }
  const std::vector<system::CycleLog>& timeline() const { return timeline_.samples(); }

 private:
  std::string created(const char* name);  // the path, remembered for discarding
  void discard() noexcept;

  std::filesystem::path dir_;
  std::optional<std::filesystem::path> created_dir_;  // the topmost directory this recorder made
  std::vector<std::filesystem::path> created_files_;
  live::LiveTally tally_;
  live::TimelineSamples timeline_;
  std::unique_ptr<system::CycleCsvWriter> cycles_;
  std::unique_ptr<system::FrameCsvWriter> frames_;
  std::unique_ptr<perception::TrajectoryJsonWriter> trajectories_;
  std::atomic<long> recorded_{0};  // cycles and frames, from both threads
  bool closed_ = false;
};

}  // namespace sonopath::apps
