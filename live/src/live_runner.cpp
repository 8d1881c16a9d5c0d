#include "sonopath/live/live_runner.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <thread>

#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/system/frame_preparer.hpp"

namespace sonopath::live {

namespace {

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // their shadow memory must not be locked
#else
constexpr bool kSanitized = false;
#endif

// What the threads share besides the buffers: flags and counters, all atomics.
struct Shared {
  std::atomic<bool> stop{false};  // camera and perception: finish
  std::atomic<bool> control_done{false};
  std::atomic<bool> abort{false};           // a worker failed: the controller brings the arm to rest and ends
  std::atomic<bool> realtime_known{false};  // the control thread has written LiveRun::realtime
  std::atomic<bool> camera_done{false};     // the source has no more frames
  std::atomic<std::uint32_t> wake{0};       // bumped on every new frame and on stop: perception waits on it
  std::atomic<long> captured{0}, blacked_out{0};
  std::atomic<long> taken{0};  // frames perception has taken from the buffer
  control::LatestValueBuffer<system::CapturedFrame> frames;
  std::exception_ptr camera_error, perception_error;  // each written by its own thread only, read after join

  void wakePerception() {
    wake.fetch_add(1, std::memory_order_release);
    wake.notify_all();
  }
  void requestStop() {
    stop.store(true);
    wakePerception();
  }
};

double msSince(std::int64_t start_ns) {
  return static_cast<double>(control::monotonicNowNs() - start_ns) * 1e-6;
}

// The camera thread: every frame the source delivers, less those a blackout hides, with its faults, into
// the latest-value buffer; with `every_frame`, each waits there until perception has taken it.
void camera(Shared& shared, system::FramePreparer& preparer, system::FrameSource& source, bool every_frame) {
  system::CapturedFrame captured;
  while (source.next(captured, shared.stop)) {
    if (!preparer.cameraLive(captured.robot_time_s)) {
      shared.blacked_out.fetch_add(1);
      continue;
    }
    preparer.corrupt(captured.frame, captured.robot_time_s);
    system::CapturedFrame& slot = shared.frames.writeSlot();
    std::swap(slot, captured);
    const long published = shared.captured.fetch_add(1) + 1;
    shared.frames.publish();
    shared.wakePerception();
    while (every_frame && shared.taken.load() < published && !shared.stop.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

struct PerceptionResults {
  RecordSink* records = nullptr;  // none: kept in the vectors
  std::vector<LiveFrame> frames;
  std::vector<core::ScanTrajectory> trajectories;
  long processed = 0;
};

// `states`: the arm's newest state for the self-filter (nullptr: the arm is not in view).
void perceive(Shared& shared, const system::FramePreparer& preparer, perception::NeckPipeline& pipeline,
              const control::RobotModel& model, const std::function<double()>& robot_time_s,
              control::LatestValueBuffer<control::RobotState>* states, system::TrajectorySink& sink,
              const Eigen::Isometry3d& base_from_camera, PerceptionResults& out) {
  perception::FrameResult result;  // reused: the pipeline refills its storage
  for (;;) {
    const std::uint32_t wake = shared.wake.load(std::memory_order_acquire);
    bool fresh = false;
    const system::CapturedFrame* f = shared.frames.readLatest(&fresh);
    if (!fresh) {
      if (shared.stop.load() || shared.camera_done.load()) return;
      shared.wake.wait(wake, std::memory_order_acquire);
      continue;
    }
    shared.taken.fetch_add(1);
    const std::int64_t taken_ns = control::monotonicNowNs();
    // A stall: the thread sleeps through the window; frames meanwhile are dropped.
    // (The window is on the robot's clock: poll it, the robot may run behind the wall clock.)
    const double stall_until = preparer.deliveredAt(robot_time_s());
    while (robot_time_s() < stall_until && !shared.stop.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    perception::RecordingFrame frame = f->frame;
    if (states)
      if (const control::RobotState* s = states->readLatest())
        preparer.placeArm(frame, base_from_camera.inverse() * model.tcpPose(s->q));
    const std::int64_t start_ns = control::monotonicNowNs();
    pipeline.process(frame, result);
    const double perception_ms = msSince(start_ns);
    sink.publish(result.trajectory, *f, base_from_camera);

    LiveFrame lf;
    lf.camera_ms = f->camera_ms;
    lf.waited_ms = static_cast<double>(taken_ns - f->capture_ns) * 1e-6;
    lf.log = system::frameLog(result.trajectory, f->robot_time_s, perception_ms);
    ++out.processed;
    if (out.records) {
      out.records->frame(lf, result.trajectory);
    } else {
      out.frames.push_back(std::move(lf));
      out.trajectories.push_back(result.trajectory);
    }
  }
}

// Runs `body` and keeps what it threw; `on_exit` runs either way (the thread's last word to the others).
template <typename Body, typename Exit>
std::thread worker(std::exception_ptr& error, Body body, Exit on_exit) {
  return std::thread([&error, body = std::move(body), on_exit = std::move(on_exit)]() mutable {
    try {
      body();
    } catch (...) {
      error = std::current_exception();
    }
    on_exit();
  });
}

// The robot PC's half: the backend's 1 kHz thread, the logger draining its ring and the state publisher.
// The ring is sized for the whole run plus a wind-down, so that a slow logger never makes it refuse a record.
class RobotHalf {
 public:
  RobotHalf(const LiveParts& parts, const LiveOptions& o, Shared& shared, const std::atomic<int>& interrupts,
            LiveRun& run)
      : parts_(parts),
        options_(o),
        shared_(shared),
        run_(run),
        ring_(16384),
        controller_(*parts.cycle, ring_, o.duration_s, interrupts, shared.abort, parts.truth) {
    if (!o.records)
      run_.cycles.reserve(static_cast<std::size_t>((o.duration_s + 4.0) * run_.control_rate_hz));
  }

  control::LatestValueBuffer<control::RobotState>& robotStates() { return controller_.robotStates(); }

  void startHelpers() {
    logger_ = worker(
        logger_error_,
        [this] {
          setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);  // below everything else
          LiveCycleRecord r;
          for (;;) {
            const bool done = shared_.control_done.load();
            while (ring_.pop(r))
              if (options_.records)
                options_.records->cycle(r);
              else
                run_.cycles.push_back(r);
            if (done) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
          }
        },
        [this] {
          if (logger_error_) shared_.abort.store(true);  // the log cannot be kept: end the run
        });
    if (parts_.state_publisher)
      publisher_ = worker(
          publisher_error_,
          [this] {
            parts_.state_publisher->run(controller_.robotStates(), controller_.status(),
                                        shared_.control_done);
          },
          [this] {
            if (publisher_error_) shared_.abort.store(true);
          });
  }

  // The control thread, until the backend returns; the real-time warning is reported from the caller's.
  void control() {
    std::thread control_thread = worker(
        control_error_,
        [this] {
          run_.realtime =
              options_.realtime
                  ? control::makeCurrentThreadRealtime(options_.realtime_priority, -1, !kSanitized)
                  : control::RealtimeGrant{false, false, false, -1, "real-time not requested"};
          shared_.realtime_known.store(true, std::memory_order_release);
          result_ = parts_.backend->control(controller_);
        },
        [this] { shared_.control_done.store(true); });
    while (!shared_.realtime_known.load(std::memory_order_acquire) && !shared_.control_done.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (shared_.realtime_known.load(std::memory_order_acquire) && !run_.realtime.warning.empty() &&
        options_.realtime && options_.on_realtime_warning)
      options_.on_realtime_warning(run_.realtime.warning);
    control_thread.join();
  }

  void joinHelpers() {
    if (logger_.joinable()) logger_.join();
    if (publisher_.joinable()) publisher_.join();
  }

  void rethrow() const {
    if (control_error_) std::rethrow_exception(control_error_);
    if (logger_error_) std::rethrow_exception(logger_error_);
    if (publisher_error_) std::rethrow_exception(publisher_error_);
  }
  void checkBackend() const {
    if (result_.status == control::BackendStatus::kCommunicationError)
      throw std::runtime_error("live: the robot backend failed: " + result_.message);
  }

  void report() const {
    run_.log_dropped = controller_.droppedRecords();
    run_.interrupted = controller_.interrupted();
    run_.stop_requested_at_s = controller_.stopRequestedAtS();
    run_.robot_clock_zero_realtime_s = controller_.robotClockZeroRealtimeS();
    run_.robot_clock_zero_realtime_at_end_s = controller_.robotClockZeroRealtimeAtEndS();
  }

 private:
  const LiveParts& parts_;
  const LiveOptions& options_;
  Shared& shared_;
  LiveRun& run_;
  control::SpscRing<LiveCycleRecord> ring_;
  LiveController controller_;
  std::exception_ptr control_error_, logger_error_, publisher_error_;
  control::BackendResult result_;
  std::thread logger_, publisher_;
};

// The camera PC's half: the camera and perception threads, and what perception publishes into.
class CameraHalf {
 public:
  // `states`: the arm's newest state for the self-filter (nullptr: the arm is not in view).
  CameraHalf(const LiveParts& parts, const LiveOptions& o, Shared& shared,
             std::function<double()> robot_time_s, control::LatestValueBuffer<control::RobotState>* states)
      : parts_(parts),
        shared_(shared),
        robot_time_s_(std::move(robot_time_s)),
        states_(states),
        base_from_camera_(parts.source->baseFromCamera()),
        pipeline_(parts.perception, parts.source->depthIntrinsics(), parts.source->recordingConfig()),
        preparer_(o.faults, parts.source->depthIntrinsics(), parts.model->description().tool,
                  o.probe_filter_margin_m),
        every_frame_(o.every_frame) {
    perceived_.records = o.records;
    if (!parts.sink) buffer_sink_ = std::make_unique<system::BufferSink>(parts.cycle->buffer());
    sink_ = parts.sink ? parts.sink : buffer_sink_.get();
  }

  void start() {
    perception_ = worker(
        shared_.perception_error,
        [this] {
          perceive(shared_, preparer_, pipeline_, *parts_.model, robot_time_s_, states_, *sink_,
                   base_from_camera_, perceived_);
        },
        [this] {
          if (shared_.perception_error) shared_.abort.store(true);
          shared_.requestStop();
        });
    camera_ = worker(
        shared_.camera_error, [this] { camera(shared_, preparer_, *parts_.source, every_frame_); },
        [this] {
          if (shared_.camera_error) shared_.abort.store(true);
          shared_.camera_done.store(true);
          shared_.wakePerception();
        });
  }

  void join() {
    if (camera_.joinable()) camera_.join();
    if (perception_.joinable()) perception_.join();
  }

  PerceptionResults& results() { return perceived_; }

 private:
  const LiveParts& parts_;
  Shared& shared_;
  std::function<double()> robot_time_s_;
  control::LatestValueBuffer<control::RobotState>* states_;
  Eigen::Isometry3d base_from_camera_;
  perception::NeckPipeline pipeline_;
  system::FramePreparer preparer_;
  bool every_frame_;
  std::unique_ptr<system::BufferSink> buffer_sink_;
  system::TrajectorySink* sink_ = nullptr;
  PerceptionResults perceived_;
  std::thread perception_, camera_;
};

void checkParts(const LiveParts& parts, const LiveOptions& o) {
  if (!parts.model || (!parts.source && !parts.backend) || (parts.backend && !parts.cycle) ||
      (!parts.backend && (!parts.sink || !parts.robot_time_s)))
    throw std::invalid_argument("runLive: a model and a source or a backend (with its cycle) are needed");
  if (!(o.duration_s > 0.0)) throw std::invalid_argument("runLive: the duration must be positive");
  if (o.faults.touchRobotState())
    throw std::invalid_argument("runLive: the robot's sensor faults are the simulator's alone");
  if (parts.source && parts.perception.traj_points > navigation::TrajectoryUpdate::kMaxPoints)
    throw ConfigError("perception.trajectory.points = " + std::to_string(parts.perception.traj_points) +
                      ": live mode hands at most " +
                      std::to_string(navigation::TrajectoryUpdate::kMaxPoints) + " poses to the controller");
}

}  // namespace

LiveRun runLive(const LiveParts& parts, const LiveOptions& o, const std::atomic<int>& interrupts) {
  const auto wall_start = std::chrono::steady_clock::now();
  checkParts(parts, o);
  auto shared = std::make_unique<Shared>();
  LiveRun run;
  run.backend = parts.backend_name;
  run.source = parts.source_name;
  run.control_rate_hz = parts.control_rate_hz;

  std::unique_ptr<RobotHalf> robot;
  if (parts.backend) robot = std::make_unique<RobotHalf>(parts, o, *shared, interrupts, run);
  std::unique_ptr<CameraHalf> camera;
  if (parts.source) {
    control::LatestValueBuffer<control::RobotState>* states = nullptr;
    if (parts.arm_in_view)
      states = parts.robot_states ? parts.robot_states : robot ? &robot->robotStates() : nullptr;
    camera = std::make_unique<CameraHalf>(
        parts, o, *shared,
        parts.robot_time_s ? parts.robot_time_s : [backend = parts.backend] { return backend->timeS(); },
        states);
  }

  if (robot) robot->startHelpers();
  if (camera) camera->start();
  if (robot) {
    robot->control();
  } else {
    // The camera PC alone: until the duration in wall time, an interrupt, a failed worker or the last frame.
    const auto end = wall_start + std::chrono::duration<double>(o.duration_s);
    while (std::chrono::steady_clock::now() < end && interrupts.load() == 0 && !shared->abort.load() &&
           !(shared->camera_done.load() && shared->stop.load()))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    run.interrupted = interrupts.load() > 0;
  }
  shared->requestStop();
  if (camera) camera->join();
  if (robot) robot->joinHelpers();

  if (robot) robot->rethrow();
  if (shared->camera_error) std::rethrow_exception(shared->camera_error);
  if (shared->perception_error) std::rethrow_exception(shared->perception_error);
  if (robot) robot->checkBackend();

  if (camera) {
    run.frames = std::move(camera->results().frames);
    run.trajectories = std::move(camera->results().trajectories);
  }
  run.frames_captured = shared->captured.load();
  if (camera) run.frames_processed = camera->results().processed;
  run.frames_dropped = run.frames_captured - run.frames_processed;  // incl. unread at the end
  run.frames_blacked_out = shared->blacked_out.load();
  if (robot) robot->report();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace sonopath::live
