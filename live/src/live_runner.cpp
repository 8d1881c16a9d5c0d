#include "sonopath/live/live_runner.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <thread>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/kinematic_backend.hpp"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/sim/arm_mjcf.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/sim_robot_backend.hpp"

namespace sonopath::live {

namespace {

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // their shadow memory must not be locked
#else
constexpr bool kSanitized = false;
#endif

// A frame on its way from the camera thread to perception.
struct CameraFrame {
  perception::RecordingFrame frame;
  double robot_time_s = 0.0;    // the controller's clock at capture
  std::int64_t capture_ns = 0;  // CLOCK_MONOTONIC at capture (release, for recordings)
  double camera_ms = 0.0;
};

// What the threads share besides the buffers: flags and counters, all atomics.
struct Shared {
  std::atomic<bool> stop{false};  // camera and perception: finish
  std::atomic<bool> control_done{false};
  std::atomic<bool> abort{false};           // a worker failed: the controller brings the arm to rest and ends
  std::atomic<bool> realtime_known{false};  // the control thread has written LiveRun::realtime
  std::atomic<std::uint32_t> wake{0};       // bumped on every new frame and on stop: perception waits on it
  std::atomic<long> captured{0}, blacked_out{0};
  control::LatestValueBuffer<CameraFrame> frames;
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

void publishFrame(Shared& shared, perception::RecordingFrame frame, double robot_time_s,
                  std::int64_t capture_ns, double camera_ms) {
  CameraFrame& slot = shared.frames.writeSlot();
  slot.frame = std::move(frame);
  shared.captured.fetch_add(1);
  slot.robot_time_s = robot_time_s;
  slot.capture_ns = capture_ns;
  slot.camera_ms = camera_ms;
  shared.frames.publish();
  shared.wakePerception();
}

double msSince(std::int64_t start_ns) {
  return static_cast<double>(control::monotonicNowNs() - start_ns) * 1e-6;
}

// The simulator's camera: its own copy of the world, posed from the newest snapshot 30 times a second.
void simCamera(Shared& shared, const LiveOptions& o, sim::SimRobotBackend& backend, sim::ScanWorld& replica,
               sim::ClinicCamera& camera) {
  std::mt19937_64 rng(o.seed ^ 0x9e3779b97f4a7c15ULL);
  control::PeriodicClock clock(static_cast<std::int64_t>(std::llround(1e9 / o.camera_rate_hz)));
  clock.start();
  int index = 0;
  while (!shared.stop.load()) {
    const std::int64_t capture_ns = control::monotonicNowNs();
    const sim::WorldSnapshot* s = backend.snapshots().readLatest();
    if (o.faults.active(FaultKind::CameraBlackout, s->time_s)) {
      shared.blacked_out.fetch_add(1);
    } else {
      replica.reset(s->q, s->people);
      auto frame = camera.capture(replica, s->people, rng, index++, s->time_s);
      if (o.faults.active(FaultKind::SkeletonLoss, s->time_s)) frame.bodies.clear();
      publishFrame(shared, std::move(frame), s->time_s, capture_ns, msSince(capture_ns));
    }
    clock.next();
  }
}

// A recording's frames, each decoded ahead and released at its timestamp.
void replayCamera(Shared& shared, const LiveOptions& o, const perception::Recording& recording,
                  const control::RobotBackend& backend) {
  const std::int64_t start_ns = control::monotonicNowNs();
  std::int64_t first_usec = 0;
  for (int i = 0; i < recording.frameCount() && !shared.stop.load(); ++i) {
    const std::int64_t decode_ns = control::monotonicNowNs();
    auto frame = recording.frame(i);
    const double decode_ms = msSince(decode_ns);
    if (i == 0) first_usec = frame.timestamp_usec;
    const std::int64_t release_ns = start_ns + (frame.timestamp_usec - first_usec) * 1000;
    while (control::monotonicNowNs() < release_ns && !shared.stop.load())  // wake now and then for stop
      control::sleepUntilNs(std::min(release_ns, control::monotonicNowNs() + 50'000'000));
    if (shared.stop.load()) break;
    const double t = backend.timeS();
    if (o.faults.active(FaultKind::CameraBlackout, t)) {
      shared.blacked_out.fetch_add(1);
      continue;
    }
    if (o.faults.active(FaultKind::SkeletonLoss, t)) frame.bodies.clear();
    publishFrame(shared, std::move(frame), t, control::monotonicNowNs(), decode_ms);
  }
}

struct PerceptionResults {
  std::vector<LiveFrame> frames;
  std::vector<core::ScanTrajectory> trajectories;
};

void perceive(Shared& shared, const LiveOptions& o, perception::NeckPipeline& pipeline,
              const control::RobotModel& model, const control::RobotBackend& backend,
              control::LatestValueBuffer<control::RobotState>& states, control::TrajectoryBuffer& buffer,
              const Eigen::Isometry3d& base_from_camera, PerceptionResults& out) {
  const auto volume = sim::probeVolume(model.description().tool, o.probe_filter_margin_m);
  perception::FrameResult result;  // reused: the pipeline refills its storage
  for (;;) {
    const std::uint32_t wake = shared.wake.load(std::memory_order_acquire);
    bool fresh = false;
    const CameraFrame* f = shared.frames.readLatest(&fresh);
    if (!fresh) {
      if (shared.stop.load()) return;
      shared.wake.wait(wake, std::memory_order_acquire);
      continue;
    }
    const std::int64_t taken_ns = control::monotonicNowNs();
    // A stall: the thread sleeps through the window; frames meanwhile are dropped.
    // (The window is on the robot's clock: poll it, the robot may run behind the wall clock.)
    const double stall_until = o.faults.activeUntil(FaultKind::PerceptionStall, backend.timeS());
    while (backend.timeS() < stall_until && !shared.stop.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    perception::RecordingFrame frame = f->frame;
    if (backend.visibleToCamera())
      if (const control::RobotState* s = states.readLatest())
        frame.robot = sim::ClinicCamera::inCamera(volume, base_from_camera.inverse() * model.tcpPose(s->q));
    const std::int64_t start_ns = control::monotonicNowNs();
    pipeline.process(frame, result);
    const double perception_ms = msSince(start_ns);
    navigation::TrajectoryUpdate& u = buffer.writeSlot();
    navigation::fillTrajectoryUpdate(result.trajectory, base_from_camera, f->robot_time_s, u);
    u.capture_monotonic_ns = f->capture_ns;
    buffer.publish();

    LiveFrame lf;
    lf.camera_ms = f->camera_ms;
    lf.waited_ms = static_cast<double>(taken_ns - f->capture_ns) * 1e-6;
    lf.log.capture_s = f->robot_time_s;
    lf.log.valid = result.trajectory.valid;
    lf.log.reason = result.trajectory.reason;
    lf.log.perception_ms = perception_ms;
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

std::vector<sim::CycleLog> cycleLogs(const LiveRun& run) {
  std::vector<sim::CycleLog> logs;
  logs.reserve(run.cycles.size());
  for (const auto& c : run.cycles) logs.push_back(c.log);
  return logs;
}

LiveRun runLive(const LiveOptions& o, const std::atomic<int>& interrupts) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto model = control::RobotModel::fromConfig(o.config, o.data_dir);
  const auto control_params = control::ControllerParams::fromConfig(o.config);
  const auto nav_params = navigation::NavigationParams::fromConfig(o.config);
  const auto perception_config = sim::cameraRatePerception(o.config);
  if (perception_config.traj_points > navigation::TrajectoryUpdate::kMaxPoints)
    throw ConfigError("perception.trajectory.points = " + std::to_string(perception_config.traj_points) +
                      ": live mode hands at most " +
                      std::to_string(navigation::TrajectoryUpdate::kMaxPoints) + " poses to the controller");

  LiveRun run;
  auto buffer = std::make_unique<control::TrajectoryBuffer>();
  auto cycle = std::make_unique<control::ControlCycle>(model, control_params, nav_params, *buffer);
  auto shared = std::make_unique<Shared>();

  // The source and the backend.
  std::unique_ptr<sim::ScanWorld> world, replica;
  std::unique_ptr<sim::ClinicCamera> camera;
  std::unique_ptr<perception::Recording> recording;
  std::unique_ptr<control::RobotBackend> backend;
  sim::SimRobotBackend* sim_backend = nullptr;
  std::unique_ptr<perception::NeckPipeline> pipeline;
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  double duration_s = o.duration_s;
  if (o.scenario) {
    run.backend = "sim";
    run.source = "sim:" + o.scenario->name;
    const auto calibration = perception::DeviceCalibration::fromFile(o.calibration_path);
    const auto intrinsics = calibration.depthIntrinsics(o.depth_mode);
    const auto world_params = sim::ScanWorldParams::fromConfig(o.config);
    world = std::make_unique<sim::ScanWorld>(model.description(), sim::PatientShape{}, world_params, o.seed);
    replica =
        std::make_unique<sim::ScanWorld>(model.description(), sim::PatientShape{}, world_params, o.seed);
    const core::JointVector q0 = sim::scanStartPose(model, *world);
    camera = std::make_unique<sim::ClinicCamera>(*world, intrinsics, o.depth_mode, o.joint_noise_m);
    auto b = std::make_unique<sim::SimRobotBackend>(*world, *o.scenario, model, q0);
    sim_backend = b.get();
    backend = std::move(b);
    base_from_camera = camera->baseFromCamera();
    pipeline = std::make_unique<perception::NeckPipeline>(
        sim::virtualCameraPerception(o.config, o.joint_noise_m), intrinsics, camera->recordingConfig());
    if (duration_s <= 0.0) duration_s = o.scenario->duration_s;
    run.control_rate_hz = 1.0 / world->timestep();
  } else {
    run.backend = "kinematic";
    run.source = o.recording;
    recording = perception::openRecording(o.recording, o.bodies);
    if (recording->frameCount() < 1) throw InputError(o.recording + ": the recording has no frames");
    // Without extrinsics in the recording, the camera stands where the simulator's does relative to the arm.
    if (recording->config().base_from_camera) {
      base_from_camera = *recording->config().base_from_camera;
    } else {
      const sim::ScanWorld placement(model.description(), sim::PatientShape{}, sim::ScanWorldParams{},
                                     o.seed);
      base_from_camera =
          sim::ClinicCamera(placement, recording->depthIntrinsics(), recording->config().depth_mode, 0.0)
              .baseFromCamera();
    }
    pipeline = std::make_unique<perception::NeckPipeline>(perception_config, recording->depthIntrinsics(),
                                                          recording->config());
    // The Panda's ready pose: the stand-in arm starts there and follows the reference.
    core::JointVector q0;
    q0 << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4;
    backend = std::make_unique<control::KinematicBackend>(model, q0, *cycle);
    if (duration_s <= 0.0) {
      const auto first = recording->frame(0).timestamp_usec;
      const auto last = recording->frame(recording->frameCount() - 1).timestamp_usec;
      duration_s = static_cast<double>(last - first) * 1e-6 + 1.0;
    }
  }

  // Sized for the whole run plus a wind-down, so that a slow logger never makes the ring refuse a record.
  control::SpscRing<LiveCycleRecord> ring(16384);
  LiveController controller(*cycle, ring, duration_s, interrupts, shared->abort, sim_backend);
  run.cycles.reserve(static_cast<std::size_t>((duration_s + 4.0) * run.control_rate_hz));
  PerceptionResults perceived;
  std::exception_ptr control_error, logger_error;
  control::BackendResult result;

  std::thread logger = worker(
      logger_error,
      [&] {
        setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);  // below everything else
        LiveCycleRecord r;
        for (;;) {
          const bool done = shared->control_done.load();
          while (ring.pop(r)) run.cycles.push_back(r);
          if (done) return;
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      },
      [] {});
  std::thread perception_thread = worker(
      shared->perception_error,
      [&] {
        perceive(*shared, o, *pipeline, model, *backend, controller.robotStates(), *buffer, base_from_camera,
                 perceived);
      },
      [&] {
        if (shared->perception_error) shared->abort.store(true);
        shared->requestStop();
      });
  std::thread camera_thread = worker(
      shared->camera_error,
      [&] {
        if (sim_backend)
          simCamera(*shared, o, *sim_backend, *replica, *camera);
        else
          replayCamera(*shared, o, *recording, *backend);
      },
      [&] {
        if (shared->camera_error) shared->abort.store(true);
      });
  std::thread control_thread = worker(
      control_error,
      [&] {
        run.realtime = o.realtime
                           ? control::makeCurrentThreadRealtime(o.realtime_priority, -1, !kSanitized)
                           : control::RealtimeGrant{false, false, false, -1, "real-time not requested"};
        shared->realtime_known.store(true, std::memory_order_release);
        result = backend->control(controller);
      },
      [&] { shared->control_done.store(true); });

  while (!shared->realtime_known.load(std::memory_order_acquire) && !shared->control_done.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (shared->realtime_known.load(std::memory_order_acquire) && !run.realtime.warning.empty() && o.realtime &&
      o.on_realtime_warning)
    o.on_realtime_warning(run.realtime.warning);
  control_thread.join();
  shared->requestStop();
  camera_thread.join();
  perception_thread.join();
  logger.join();

  if (control_error) std::rethrow_exception(control_error);
  if (logger_error) std::rethrow_exception(logger_error);
  if (shared->camera_error) std::rethrow_exception(shared->camera_error);
  if (shared->perception_error) std::rethrow_exception(shared->perception_error);
  if (result.status == control::BackendStatus::CommunicationError)
    throw std::runtime_error("live: the robot backend failed: " + result.message);

  run.frames = std::move(perceived.frames);
  run.trajectories = std::move(perceived.trajectories);
  run.frames_captured = shared->captured.load();
  run.frames_dropped = run.frames_captured - static_cast<long>(run.frames.size());  // incl. unread at the end
  run.frames_blacked_out = shared->blacked_out.load();
  run.log_dropped = controller.droppedRecords();
  run.interrupted = controller.interrupted();
  run.stop_requested_at_s = controller.stopRequestedAtS();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace sonopath::live
