#include "sonopath/experiment/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/experiment/trajectory_evaluation.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/sim/arm_mjcf.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/ground_truth.hpp"
#include "sonopath/sim/scene_snapshot.hpp"
#include "sonopath/sim/virtual_kinect.hpp"
#include "sonopath/sim/world_truth.hpp"
#include "sonopath/system/camera_rate_perception.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "sonopath/system/frame_preparer.hpp"
#include "sonopath/system/trajectory_sink.hpp"

namespace sonopath::experiment {

namespace {

// The perception thread: frames in capture order, results in the same order. Wall time only; the simulation
// decides when a result counts.
class PerceptionWorker {
 public:
  explicit PerceptionWorker(perception::NeckPipeline& pipeline)
      : pipeline_(pipeline), thread_([this] { run(); }) {}
  ~PerceptionWorker() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void submit(perception::RecordingFrame frame) {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(frame));
    }
    wake_.notify_all();
  }
  // The next result in order, waiting for it if need be.
  perception::FrameResult next() {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return !results_.empty() || error_; });
    if (error_) std::rethrow_exception(error_);
    auto r = std::move(results_.front());
    results_.pop_front();
    return r;
  }

 private:
  void run() {
    for (;;) {
      perception::RecordingFrame job;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
        if (stop_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      try {
        auto r = pipeline_.process(job);
        std::lock_guard lock(mutex_);
        results_.push_back(std::move(r));
      } catch (...) {
        std::lock_guard lock(mutex_);
        error_ = std::current_exception();
      }
      done_.notify_all();
    }
  }

  perception::NeckPipeline& pipeline_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<perception::RecordingFrame> jobs_;
  std::deque<perception::FrameResult> results_;
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread thread_;  // last: starts once the rest is built
};

// Distance from p to the polyline through `pts` (two points or more).
double polylineDistance(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& pts) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector3d ab = pts[i + 1] - pts[i];
    const double s = std::clamp((p - pts[i]).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
    best = std::min(best, (pts[i] + s * ab - p).norm());
  }
  return best;
}

// The probe's point on the skin against the true scan line (world), while it scans in contact.
std::optional<double> scanLineError(const sim::ScanWorld& world, const sim::TruthFrame& truth,
                                    const Eigen::Isometry3d& world_from_camera) {
  const auto& contact = world.truth().contact;
  if (!contact.touching || !truth.trajectory.valid || truth.trajectory.skin_points_m.size() < 2)
    return std::nullopt;
  std::vector<Eigen::Vector3d> line;
  for (const auto& p : truth.trajectory.skin_points_m) line.push_back(world_from_camera * p);
  const Eigen::Vector3d skin = world.truth().tcp.translation() + contact.indentation_m * contact.skin_normal;
  return polylineDistance(skin, line);
}

// A perception result into its frame's log (made at capture), against the scene's frame at capture (none:
// patient absent).
void logResult(system::FrameLog& fl, const perception::FrameResult& result,
               const std::optional<core::ScanFrame>& true_frame) {
  const auto& tr = result.trajectory;
  system::FrameLog logged = system::frameLog(tr, fl.capture_s, result.times.total_ms);
  logged.surface_err_m = fl.surface_err_m;
  if (true_frame && !std::isnan(tr.origin_sigma_m)) {
    logged.origin_err_m = (tr.frame.origin_m - true_frame->origin_m).norm();
    if (tr.valid) logged.azimuth_err_rad = azimuthErrorRad(tr, *true_frame);
  }
  fl = logged;
}

// The faults as they strike the scene's patient.
system::SensorFaults patientFaults(system::SensorFaults faults) {
  faults.patient_body_id = sim::ClinicScene::kPatientBodyId;
  return faults;
}

// Pictures of the scene at the requested times, in order.
class SnapshotSchedule {
 public:
  SnapshotSchedule(const sim::ClinicScene& scene, std::vector<double> times_s)
      : times_s_(std::move(times_s)) {
    std::sort(times_s_.begin(), times_s_.end());
    if (!times_s_.empty()) renderer_ = std::make_unique<sim::SceneSnapshot>(scene);
  }
  void take(double t_s, navigation::Mode mode, std::vector<Snapshot>& out) {
    for (; next_ < times_s_.size() && times_s_[next_] <= t_s; ++next_)
      out.push_back({t_s, mode, renderer_->render()});
  }

 private:
  std::vector<double> times_s_;
  std::size_t next_ = 0;
  std::unique_ptr<sim::SceneSnapshot> renderer_;
};

// One run's world, camera, perception and controller, wired as the robot would be: the camera captures at
// its rate, perception's results reach the buffer after their latency, the controller runs every cycle.
class LoopRun {
 public:
  explicit LoopRun(const ClosedLoopOptions& o)
      : o_(o),
        model_(control::RobotModel::fromRobotConfig(o.config.robot, o.data_dir)),
        intrinsics_(perception::readCalibrationJson(o.calibration_path).depthIntrinsics(o.depth_mode)),
        world_(model_.description(), sim::PatientShape{}, o.config.simulation, o.seed),
        script_(o.scenario),
        camera_(world_, intrinsics_, o.depth_mode, o.joint_noise_m),
        pipeline_(sim::virtualCameraPerception(o.config, o.joint_noise_m), intrinsics_,
                  camera_.recordingConfig()),
        buffer_(std::make_unique<system::TrajectoryBuffer>()),
        cycle_(
            std::make_unique<system::ControlCycle>(model_, o.config.control, o.config.navigation, *buffer_)),
        sink_(*buffer_),
        worker_(pipeline_),
        frames_(patientFaults(o.faults), intrinsics_, model_.description().tool, o.probe_filter_margin_m),
        rng_(o.seed ^ 0x9e3779b97f4a7c15ULL),
        fault_rng_(o.seed ^ 0x5851f42d4c957f2dULL),  // its own stream: no fault, no change
        snapshots_(world_.scene(), o.snapshot_times_s) {
    const core::JointVector q0 = sim::scanStartPose(model_, world_);
    script_.at(0.0, world_, people_, disturbance_);
    world_.reset(q0, people_);
    truth_settings_.side = camera_.recordingConfig().artery_side;
    dt_ = world_.timestep();
    frame_every_ = std::max(1L, static_cast<long>(std::llround(1.0 / (o.camera_rate_hz * dt_))));
    latency_cycles_ = static_cast<long>(std::llround(o.perception_latency_s / dt_));
  }

  double timestep() const { return dt_; }

  // Control cycle k at time t; false once the run may end (the task complete, see end_when_complete_after_s).
  bool step(long k, double t, ClosedLoopRun& run) {
    script_.at(t, world_, people_, disturbance_);
    if (k % frame_every_ == 0 && frames_.cameraLive(t)) capture(k, t, run);
    while (!in_flight_.empty() && in_flight_.front().first <= k) deliver(run);

    control::RobotState state = world_.robotState(t);
    o_.faults.corrupt(state, fault_rng_);
    const control::StopReason stop = cycle_->step(state);
    const system::CycleOutput& out = cycle_->output();
    mode_ = out.navigation.mode;
    system::CycleLog c = system::cycleLog(state, out, stop);
    c.force_bias_true_N = o_.faults.forceBiasAt(t) + world_.sensorForceBias();
    world_.step(out.control.tau_full_Nm, people_, disturbance_);
    sim::addTruth(c, world_, disturbance_);
    if (stop == control::StopReason::kNone)
      run.passivity.observe(t, passivitySample(out));
    else
      run.passivity.pause();
    run.cycles.push_back(c);
    snapshots_.take(t, mode_, run.snapshots);
    return !(o_.end_when_complete_after_s && t > *o_.end_when_complete_after_s && c.progress_complete);
  }

 private:
  // The camera: depth and skeletons of this instant, to perception; the scene's truth for the frame's log.
  void capture(long k, double t, ClosedLoopRun& run) {
    perception::RecordingFrame f =
        camera_.capture(world_, people_, rng_, static_cast<int>(run.frames.size()), t);
    frames_.corrupt(f, t);
    frames_.placeArm(f, camera_.cameraFromWorld() * world_.truth().tcp);
    worker_.submit(std::move(f));
    const double due_s = frames_.deliveredAt(static_cast<double>(k + latency_cycles_) * dt_);
    in_flight_.emplace_back(std::max(k + latency_cycles_, static_cast<long>(std::llround(due_s / dt_))), t);

    system::FrameLog fl;
    fl.capture_s = t;
    std::optional<sim::TruthFrame> truth;
    if (people_.patient_present)
      truth = sim::truthFromScene(world_.scene(), camera_.cameraFromWorld(), truth_settings_);
    truth_frames_.push_back(truth ? std::optional(truth->trajectory.frame) : std::nullopt);
    if (mode_ == navigation::Mode::kScanning && truth)
      fl.surface_err_m = scanLineError(world_, *truth, camera_.kinect().worldFromCamera());
    run.frames.push_back(fl);
  }

  // The storage at this cycle's instant, as the law holds it (its x̃, x̃̇, M_d, the K_d(t) it applied, the
  // tank), against the work the world's wrench did on the TCP's true motion up to now: the ledger's own
  // measure of the port (the wrist sensor, the model's kinematics) is not used.
  control::PassivitySample passivitySample(const system::CycleOutput& out) const {
    control::PassivitySample p;
    p.error = out.control.error;
    p.error_rate = out.control.error_rate;
    p.inertia = o_.config.control.desired_inertia;
    p.stiffness = out.control.stiffness;
    p.tank_J = out.control.tank_J;
    p.environment_work_J = world_.truth().environment_work_J;
    return p;
  }

  // The oldest result in flight, now due: logged, and published to the controller's buffer.
  void deliver(ClosedLoopRun& run) {
    const auto result = worker_.next();
    const auto index = static_cast<std::size_t>(result.trajectory.index);
    logResult(run.frames[index], result, truth_frames_[index]);
    system::CapturedFrame captured;  // as live's camera stamps it: the controller's clock at capture
    captured.robot_time_s = in_flight_.front().second;
    sink_.publish(result.trajectory, captured, camera_.baseFromCamera());
    in_flight_.pop_front();
  }

  const ClosedLoopOptions& o_;
  const control::RobotModel model_;
  const perception::CameraIntrinsics intrinsics_;
  sim::ScanWorld world_;
  sim::ClosedLoopScript script_;
  sim::PeoplePose people_;
  sim::ProbeDisturbance disturbance_;
  sim::ClinicCamera camera_;
  perception::NeckPipeline pipeline_;
  sim::TruthSettings truth_settings_;
  std::unique_ptr<system::TrajectoryBuffer> buffer_;
  std::unique_ptr<system::ControlCycle> cycle_;
  system::BufferSink sink_;
  PerceptionWorker worker_;  // after the pipeline it runs: its thread ends before the pipeline goes
  system::FramePreparer frames_;
  std::mt19937_64 rng_, fault_rng_;
  SnapshotSchedule snapshots_;
  double dt_ = 0.001;
  long frame_every_ = 1, latency_cycles_ = 0;
  std::deque<std::pair<long, double>> in_flight_;  // delivery cycle, capture time
  navigation::Mode mode_ = navigation::Mode::kWaiting;
  std::vector<std::optional<core::ScanFrame>> truth_frames_;  // per captured frame, camera coordinates
};

}  // namespace

ClosedLoopRun runClosedLoop(const ClosedLoopOptions& o, const std::function<void(double, double)>& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  LoopRun loop(o);
  const double dt = loop.timestep();
  const double duration = o.duration_s > 0.0 ? o.duration_s : o.scenario.duration_s;
  const long cycles = static_cast<long>(std::llround(duration / dt));
  ClosedLoopRun run;
  run.control_rate_hz = 1.0 / dt;
  run.cycles.reserve(static_cast<std::size_t>(cycles));
  for (long k = 0; k < cycles; ++k) {
    const double t = static_cast<double>(k) * dt;
    const bool go_on = loop.step(k, t, run);
    if (progress && k % 1000 == 0) progress(t, duration);
    if (!go_on) break;
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace sonopath::experiment
