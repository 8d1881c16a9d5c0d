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
// the latest-value buffer.
void camera(Shared& shared, system::FramePreparer& preparer, system::FrameSource& source) {
  system::CapturedFrame captured;
  while (source.next(captured, shared.stop)) {
    if (!preparer.cameraLive(captured.robot_time_s)) {
      shared.blacked_out.fetch_add(1);
      continue;
    }
    preparer.corrupt(captured.frame, captured.robot_time_s);
    system::CapturedFrame& slot = shared.frames.writeSlot();
    std::swap(slot, captured);
    shared.captured.fetch_add(1);
    shared.frames.publish();
    shared.wakePerception();
  }
}

struct PerceptionResults {
  std::vector<LiveFrame> frames;
  std::vector<core::ScanTrajectory> trajectories;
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
    out.frames.push_back(std::move(lf));
    out.trajectories.push_back(result.trajectory);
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

}  // namespace

std::vector<system::CycleLog> cycleLogs(const LiveRun& run) {
  std::vector<system::CycleLog> logs;
  logs.reserve(run.cycles.size());
  for (const auto& c : run.cycles) logs.push_back(c.log);
  return logs;
}

LiveRun runLive(const LiveParts& parts, const LiveOptions& o, const std::atomic<int>& interrupts) {
  const auto wall_start = std::chrono::steady_clock::now();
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
  const control::RobotModel& model = *parts.model;
  const double duration_s = o.duration_s;
  auto shared = std::make_unique<Shared>();
  LiveRun run;
  run.backend = parts.backend_name;
  run.source = parts.source_name;
  run.control_rate_hz = parts.control_rate_hz;

  // The robot PC's half: the backend's 1 kHz thread and the logger. The ring is sized for the whole run plus
  // a wind-down, so that a slow logger never makes it refuse a record.
  std::unique_ptr<control::SpscRing<LiveCycleRecord>> ring;
  std::unique_ptr<LiveController> controller;
  std::exception_ptr control_error, logger_error, publisher_error;
  control::BackendResult result;
  std::thread logger, control_thread, publisher;
  if (parts.backend) {
    ring = std::make_unique<control::SpscRing<LiveCycleRecord>>(16384);
    controller = std::make_unique<LiveController>(*parts.cycle, *ring, duration_s, interrupts, shared->abort,
                                                  parts.truth);
    run.cycles.reserve(static_cast<std::size_t>((duration_s + 4.0) * run.control_rate_hz));
  }
  const std::function<double()> robot_time_s =
      parts.robot_time_s ? parts.robot_time_s : [backend = parts.backend] { return backend->timeS(); };

  // The camera PC's half: camera and perception threads.
  std::unique_ptr<perception::NeckPipeline> pipeline;
  std::unique_ptr<system::FramePreparer> preparer;
  std::unique_ptr<system::BufferSink> buffer_sink;
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  control::LatestValueBuffer<control::RobotState>* states = nullptr;
  if (parts.source) {
    base_from_camera = parts.source->baseFromCamera();
    pipeline = std::make_unique<perception::NeckPipeline>(parts.perception, parts.source->depthIntrinsics(),
                                                          parts.source->recordingConfig());
    preparer = std::make_unique<system::FramePreparer>(o.faults, parts.source->depthIntrinsics(),
                                                       model.description().tool, o.probe_filter_margin_m);
    if (!parts.sink) buffer_sink = std::make_unique<system::BufferSink>(parts.cycle->buffer());
    if (parts.arm_in_view) states = parts.robot_states ? parts.robot_states : &controller->robotStates();
  }
  system::TrajectorySink* sink = parts.sink ? parts.sink : buffer_sink.get();
  PerceptionResults perceived;
  std::thread perception_thread, camera_thread;

  if (controller) {
    logger = worker(
        logger_error,
        [&] {
          setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);  // below everything else
          LiveCycleRecord r;
          for (;;) {
            const bool done = shared->control_done.load();
            while (ring->pop(r)) run.cycles.push_back(r);
            if (done) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
          }
        },
        [] {});
  }
  if (controller && parts.state_publisher)
    publisher = worker(
        publisher_error,
        [&] {
          parts.state_publisher->run(controller->robotStates(), controller->status(), shared->control_done);
        },
        [&] {
          if (publisher_error) shared->abort.store(true);
        });
  if (parts.source) {
    perception_thread = worker(
        shared->perception_error,
        [&] {
          perceive(*shared, *preparer, *pipeline, model, robot_time_s, states, *sink, base_from_camera,
                   perceived);
        },
        [&] {
          if (shared->perception_error) shared->abort.store(true);
          shared->requestStop();
        });
    camera_thread = worker(
        shared->camera_error, [&] { camera(*shared, *preparer, *parts.source); },
        [&] {
          if (shared->camera_error) shared->abort.store(true);
          shared->camera_done.store(true);
          shared->wakePerception();
        });
  }
  if (controller) {
    control_thread = worker(
        control_error,
        [&] {
          run.realtime = o.realtime
                             ? control::makeCurrentThreadRealtime(o.realtime_priority, -1, !kSanitized)
                             : control::RealtimeGrant{false, false, false, -1, "real-time not requested"};
          shared->realtime_known.store(true, std::memory_order_release);
          result = parts.backend->control(*controller);
        },
        [&] { shared->control_done.store(true); });
    while (!shared->realtime_known.load(std::memory_order_acquire) && !shared->control_done.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (shared->realtime_known.load(std::memory_order_acquire) && !run.realtime.warning.empty() &&
        o.realtime && o.on_realtime_warning)
      o.on_realtime_warning(run.realtime.warning);
    control_thread.join();
  } else {
    // The camera PC alone: until the duration in wall time, an interrupt, a failed worker or the last frame.
    const auto end = wall_start + std::chrono::duration<double>(duration_s);
    while (std::chrono::steady_clock::now() < end && interrupts.load() == 0 && !shared->abort.load() &&
           !(shared->camera_done.load() && shared->stop.load()))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    run.interrupted = interrupts.load() > 0;
  }
  shared->requestStop();
  if (camera_thread.joinable()) camera_thread.join();
  if (perception_thread.joinable()) perception_thread.join();
  if (logger.joinable()) logger.join();
  if (publisher.joinable()) publisher.join();

  if (control_error) std::rethrow_exception(control_error);
  if (logger_error) std::rethrow_exception(logger_error);
  if (publisher_error) std::rethrow_exception(publisher_error);
  if (shared->camera_error) std::rethrow_exception(shared->camera_error);
  if (shared->perception_error) std::rethrow_exception(shared->perception_error);
  if (result.status == control::BackendStatus::kCommunicationError)
    throw std::runtime_error("live: the robot backend failed: " + result.message);

  run.frames = std::move(perceived.frames);
  run.trajectories = std::move(perceived.trajectories);
  run.frames_captured = shared->captured.load();
  run.frames_dropped = run.frames_captured - static_cast<long>(run.frames.size());  // incl. unread at the end
  run.frames_blacked_out = shared->blacked_out.load();
  if (controller) {
    run.log_dropped = controller->droppedRecords();
    run.interrupted = controller->interrupted();
    run.stop_requested_at_s = controller->stopRequestedAtS();
    run.robot_clock_zero_realtime_s = controller->robotClockZeroRealtimeS();
    run.robot_clock_zero_realtime_at_end_s = controller->robotClockZeroRealtimeAtEndS();
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace sonopath::live
