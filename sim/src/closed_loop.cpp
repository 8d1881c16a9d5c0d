#include "sonopath/sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "sonopath/control/control_cycle.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/sim/arm_mjcf.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/ground_truth.hpp"
#include "sonopath/sim/scene_snapshot.hpp"
#include "sonopath/sim/trajectory_evaluation.hpp"
#include "sonopath/sim/virtual_kinect.hpp"

namespace sonopath::sim {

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

// Distance from p to the polyline through `pts`.
double polylineDistance(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& pts) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector3d ab = pts[i + 1] - pts[i];
    const double s = std::clamp((p - pts[i]).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
    best = std::min(best, (pts[i] + s * ab - p).norm());
  }
  return best;
}

}  // namespace

perception::PerceptionConfig cameraRatePerception(const core::ConfigTree& config) {
  auto c = perception::PerceptionConfig::fromConfig(config);
  if (!config.has("perception.method")) c.method = perception::PerceptionMethod::Fast;
  return c;
}

perception::PerceptionConfig virtualCameraPerception(const core::ConfigTree& config, double joint_noise_m) {
  auto c = cameraRatePerception(config);
  c.joint_noise_m = joint_noise_m;
  return c;
}

CycleLog cycleLog(const control::RobotState& state, const control::CycleOutput& out) {
  CycleLog c;
  c.t_s = state.time_s;
  c.mode = out.navigation.mode;
  c.a_h = out.navigation.a_h;
  c.a_p = out.navigation.a_p;
  c.a_f = out.navigation.a_f;
  c.k_d1 = out.control.stiffness[0];
  c.err_m = out.control.error.head<3>().norm();
  c.rot_err_rad = out.control.error.tail<3>().norm();
  c.w_d_rad_s = out.navigation.desired.velocity.tail<3>().norm();
  c.x_d = out.navigation.desired.position_m;
  c.x = out.terms.tcp_position_m;
  c.fz_N = out.control.fz_probe_N;
  c.tau_Nm = out.control.tau_libfranka_Nm;
  c.q = state.q;
  c.t_p_s = out.navigation.progress_s;
  c.progress_complete = out.navigation.progress_complete;
  c.stopped = out.control.stopped;
  c.stop_reason = out.control.reason;
  c.flags = out.control.flags;
  c.tank_J = out.control.tank_J;
  c.tank_injected_W = out.control.tank_injected_W;
  c.tank_dissipated_W = out.control.tank_dissipated_W;
  c.tank_deficit_J = out.control.tank_deficit_J;
  return c;
}

void addTruth(CycleLog& c, const ScanWorld& world, const ProbeDisturbance& disturbance) {
  const auto& truth = world.truth();
  c.touching = truth.contact.touching;
  c.contact_force_N = truth.contact.force_on_probe_N.norm();
  c.grabbed = disturbance.grabbed;
  c.grip_gap_m = disturbance.grabbed ? (disturbance.grip_target_m - world.gripPoint()).norm() : 0.0;
}

ClosedLoopRun runClosedLoop(const ClosedLoopOptions& o, const std::function<void(double, double)>& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto model = control::RobotModel::fromConfig(o.config, o.data_dir);
  const auto control_params = control::ControllerParams::fromConfig(o.config);
  const auto nav_params = navigation::NavigationParams::fromConfig(o.config);
  const auto perception_config = virtualCameraPerception(o.config, o.joint_noise_m);
  const auto calibration = perception::DeviceCalibration::fromFile(o.calibration_path);
  const auto intrinsics = calibration.depthIntrinsics(o.depth_mode);

  ScanWorld world(model.description(), PatientShape{}, o.world, o.seed);
  const core::JointVector q0 = scanStartPose(model, world);
  ScanScript script(o.scenario);
  PeoplePose people;
  ProbeDisturbance disturbance;
  script.at(0.0, world, people, disturbance);
  world.reset(q0, people);

  ClinicCamera camera(world, intrinsics, o.depth_mode, o.joint_noise_m);
  const Eigen::Isometry3d& cam_from_world = camera.cameraFromWorld();
  const Eigen::Isometry3d& base_from_camera = camera.baseFromCamera();
  const perception::RecordingConfig& rec = camera.recordingConfig();
  perception::NeckPipeline pipeline(perception_config, intrinsics, rec);
  TruthSettings truth_settings;
  truth_settings.side = rec.artery_side;

  auto buffer = std::make_unique<control::TrajectoryBuffer>();
  auto cycle = std::make_unique<control::ControlCycle>(model, control_params, nav_params, *buffer);
  PerceptionWorker worker(pipeline);
  const auto probe_volume = probeVolume(model.description().tool, o.probe_filter_margin_m);

  std::mt19937_64 rng(o.seed ^ 0x9e3779b97f4a7c15ULL);
  std::mt19937_64 fault_rng(o.seed ^ 0x5851f42d4c957f2dULL);  // its own stream: no fault, no change
  double previous_capture_s = -1.0;

  const double dt = world.timestep();
  const double duration = o.duration_s > 0.0 ? o.duration_s : o.scenario.duration_s;
  const long cycles = static_cast<long>(std::llround(duration / dt));
  const long frame_every = std::max(1L, static_cast<long>(std::llround(1.0 / (o.camera_rate_hz * dt))));
  const long latency_cycles = static_cast<long>(std::llround(o.perception_latency_s / dt));
  ClosedLoopRun run;
  run.control_rate_hz = 1.0 / dt;
  run.cycles.reserve(static_cast<std::size_t>(cycles));
  std::deque<std::pair<long, double>> in_flight;  // delivery cycle, capture time
  std::unique_ptr<SceneSnapshot> snapshots;
  if (!o.snapshot_times_s.empty()) snapshots = std::make_unique<SceneSnapshot>(world.scene());
  std::vector<double> snapshot_times = o.snapshot_times_s;
  std::sort(snapshot_times.begin(), snapshot_times.end());
  std::size_t next_snapshot = 0;
  navigation::Mode mode = navigation::Mode::Waiting;
  std::vector<std::optional<core::ScanFrame>> truth_frames;  // per captured frame, camera coordinates

  for (long k = 0; k < cycles; ++k) {
    const double t = static_cast<double>(k) * dt;
    script.at(t, world, people, disturbance);

    if (k % frame_every == 0 && !o.faults.cameraDark(t)) {  // the camera: depth and skeletons of this instant
      perception::RecordingFrame f =
          camera.capture(world, people, rng, static_cast<int>(run.frames.size()), t);
      o.faults.corrupt(f, t, previous_capture_s, ClinicScene::kPatientBodyId, camera.kinect().rays());
      previous_capture_s = t;
      f.robot = ClinicCamera::inCamera(probe_volume, cam_from_world * world.truth().tcp);
      worker.submit(std::move(f));
      const double due_s = o.faults.deliveredAt(static_cast<double>(k + latency_cycles) * dt);
      in_flight.emplace_back(std::max(k + latency_cycles, static_cast<long>(std::llround(due_s / dt))), t);
      FrameLog fl;
      fl.capture_s = t;
      const auto& contact = world.truth().contact;
      std::optional<TruthFrame> truth;
      if (people.patient_present) truth = truthFromScene(world.scene(), cam_from_world, truth_settings);
      truth_frames.push_back(truth ? std::optional(truth->trajectory.frame) : std::nullopt);
      if (mode == navigation::Mode::Scanning && contact.touching && truth) {
        if (truth->trajectory.valid) {
          std::vector<Eigen::Vector3d> line;
          for (const auto& p : truth->trajectory.skin_points_m)
            line.push_back(camera.kinect().worldFromCamera() * p);
          const Eigen::Vector3d skin =
              world.truth().tcp.translation() + contact.indentation_m * contact.skin_normal;
          fl.surface_err_m = polylineDistance(skin, line);
        }
      }
      run.frames.push_back(fl);
    }
    while (!in_flight.empty() && in_flight.front().first <= k) {  // perception results due now
      const auto result = worker.next();
      auto& fl = run.frames[static_cast<std::size_t>(result.trajectory.index)];
      fl.valid = result.trajectory.valid;
      fl.reason = result.trajectory.reason;
      fl.perception_ms = result.times.total_ms;
      const auto& tr = result.trajectory;
      fl.origin_sigma_m = std::isnan(tr.origin_sigma_m) ? -1.0 : tr.origin_sigma_m;
      fl.azimuth_sigma_rad = std::isnan(tr.azimuth_sigma_rad) ? -1.0 : tr.azimuth_sigma_rad;
      fl.from_surface = tr.frame_from_surface;
      if (const auto& true_frame = truth_frames[static_cast<std::size_t>(tr.index)];
          true_frame && !std::isnan(tr.origin_sigma_m)) {
        fl.origin_err_m = (tr.frame.origin_m - true_frame->origin_m).norm();
        if (tr.valid) fl.azimuth_err_rad = azimuthErrorRad(tr, *true_frame);
      }
      navigation::fillTrajectoryUpdate(result.trajectory, base_from_camera, in_flight.front().second,
                                       buffer->writeSlot());
      buffer->publish();
      in_flight.pop_front();
    }

    control::RobotState state = world.robotState(t);
    o.faults.corrupt(state, fault_rng);
    const auto& out = cycle->step(state);
    mode = out.navigation.mode;
    CycleLog c = cycleLog(state, out);
    world.step(out.control.tau_full_Nm, people, disturbance);
    addTruth(c, world, disturbance);
    run.cycles.push_back(c);
    while (snapshots && next_snapshot < snapshot_times.size() && snapshot_times[next_snapshot] <= t) {
      run.snapshots.push_back({t, mode, snapshots->render()});
      ++next_snapshot;
    }
    if (progress && k % 1000 == 0) progress(t, duration);
    if (o.end_when_complete_after_s >= 0.0 && t > o.end_when_complete_after_s && c.progress_complete) break;
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace sonopath::sim
