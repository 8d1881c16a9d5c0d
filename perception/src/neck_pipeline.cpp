#include "sonopath/perception/neck_pipeline.hpp"

#include <chrono>
#include <sstream>

#include "sonopath/perception/scan_line_fit.hpp"
#include "sonopath/perception/trajectory_builder.hpp"

namespace sonopath::perception {

namespace {

class Stopwatch {
 public:
  double lapMs() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

NeckPipeline::NeckPipeline(const PerceptionConfig& config, const CameraIntrinsics& intrinsics,
                           const RecordingConfig& recording)
    : config_(config),
      intrinsics_(intrinsics),
      rays_(intrinsics),
      recording_(recording),
      estimator_(config, recording.artery_side),
      anchor_(config.anchor_time_constant_s, config.filter_reset_s),
      mls_(config.mls_radius_m, config.mls_order) {}

FrameResult NeckPipeline::process(const RecordingFrame& frame) {
  FrameResult r;
  auto& t = r.trajectory;
  t.index = frame.index;
  t.timestamp_usec = frame.timestamp_usec;
  Stopwatch total, watch;
  std::vector<Eigen::Vector3d> measured_skin;  // the frame anchor's input, per abscissa
  const auto finish = [&](std::string reason) {
    t.valid = reason.empty();
    t.reason = std::move(reason);
    if (t.frame_valid) t.frame = anchor_.update(t.frame, measured_skin, frame.timestamp_usec);
    r.times.total_ms = total.lapMs();
    return r;
  };
  const auto finishWith = [&](BuiltTrajectory built) {
    measured_skin = std::move(built.measured_skin_m);
    if (!built.valid) return finish(built.reason);
    t.skin_points_m = std::move(built.skin_points_m);
    t.normals = std::move(built.normals);
    t.poses = std::move(built.poses);
    return finish("");
  };

  r.roles = selectPatient(frame.bodies, recording_.patient_body_id, config_);
  t.hands_m = otherHands(frame.bodies, r.roles);
  if (!r.roles.patient) {
    estimator_.reset();
    anchor_.reset();
    return finish("no patient");
  }
  const auto scan_frame = estimator_.update(frame.bodies[*r.roles.patient], frame.timestamp_usec);
  r.times.frame_ms = watch.lapMs();
  if (!scan_frame) return finish("degenerate skeleton: cannot build the scan frame");
  t.frame = *scan_frame;
  if (!estimator_.settled())
    return finish("scan frame settling: " + std::to_string(config_.filter_settle_frames) +
                  " frames after the patient appeared are needed to filter the joints");
  t.frame_valid = true;

  CylinderCrop crop;
  crop.frame = *scan_frame;
  crop.radius_m = config_.crop_radius_m;
  crop.x_min_m = config_.crop_x_min_m;
  crop.x_max_m = config_.crop_x_max_m;
  crop.exclusions_m = t.hands_m;
  crop.exclusion_radius_m = config_.hand_exclusion_m;
  crop.robot = frame.robot;
  r.neck_raw = frame.cloud_m ? crop.apply(*frame.cloud_m) : crop.apply(frame.depth_mm, rays_, intrinsics_);
  r.crop = crop;
  r.times.crop_ms = watch.lapMs();
  if (static_cast<int>(r.neck_raw->size()) < config_.min_neck_points)
    return finish("neck occluded or out of view: " + std::to_string(r.neck_raw->size()) +
                  " points in the neck cylinder (need " + std::to_string(config_.min_neck_points) + ")");

  if (config_.method == PerceptionMethod::Fast) {
    auto built = fitScanLine(*r.neck_raw, *scan_frame, config_);
    r.times.trajectory_ms = watch.lapMs();
    return finishWith(std::move(built));
  }

  const auto smoothed = mls_.smooth(*r.neck_raw);
  r.neck_smoothed = smoothed.cloud;
  r.fit_rms_m = smoothed.residual_rms_m;
  r.times.mls_ms = watch.lapMs();
  if (r.fit_rms_m > config_.max_fit_rms_m) {
    std::ostringstream s;
    s.precision(2);
    s << std::fixed << "poor fit: MLS residual " << r.fit_rms_m * 1e3 << " mm RMS (limit "
      << config_.max_fit_rms_m * 1e3 << " mm)";
    return finish(s.str());
  }

  r.slice = sliceSurface(*r.neck_smoothed, *scan_frame);
  r.times.surface_ms = watch.lapMs();

  auto built = buildTrajectory(r.slice, *r.neck_smoothed, *scan_frame, config_);
  r.times.trajectory_ms = watch.lapMs();
  return finishWith(std::move(built));
}

}  // namespace sonopath::perception
