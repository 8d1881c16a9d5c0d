#include "sonopath/perception/neck_pipeline.hpp"

#include <chrono>
#include <limits>

#include "head_tracker.hpp"
#include "mls_smoother.hpp"
#include "neck_cylinder.hpp"
#include "patient_selector.hpp"
#include "scan_frame_anchor.hpp"
#include "scan_frame_estimator.hpp"
#include "scan_line_fit.hpp"
#include "sonopath/perception/ray_table.hpp"
#include "surface_slicer.hpp"
#include "trajectory_builder.hpp"

namespace sonopath::perception {

namespace {

// Room reserved up front so that a frame allocates nothing: people in view (the Kinect tracks up to six)
// and exclusion capsules of the robot.
constexpr std::size_t kReservedBodies = 6, kReservedCapsules = 8;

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

struct NeckPipeline::Impl {
  enum class Pass { kLive, kEstimate, kGiven };

  Impl(const PerceptionConfig& config, const CameraIntrinsics& intrinsics, const RecordingConfig& recording);
  void run(const RecordingFrame& frame, Pass pass, const std::optional<FrameEstimate>& given,
           FrameResult& out);
  void prepare(FrameResult& out) const;  // room for the largest frame, so that process() allocates nothing
  void crop(const RecordingFrame& frame, const core::ScanFrame& scan_frame, FrameResult& out) const;
  std::vector<std::optional<FrameEstimate>> smoothedEstimates() const;

  PerceptionConfig config_;
  CameraIntrinsics intrinsics_;
  RayTable rays_;
  RecordingConfig recording_;
  ScanFrameEstimator estimator_;
  ScanFrameAnchor anchor_;
  MlsSmoother mls_;
  ScanLineFit fast_;
  CylinderFit cylinder_;
  HeadTracker head_;
  CylinderCrop head_crop_;
  Cloud head_points_;
  std::vector<bool> estimated_;  // offline: per estimate() call, whether it gave an estimate
  std::vector<std::optional<FrameEstimate>> smoothed_;  // offline: per estimate() call, smoothed
  BuiltTrajectory built_;                               // this frame's trajectory, either method
  std::size_t max_points_;                              // a depth image's worth
};

NeckPipeline::NeckPipeline(const PerceptionConfig& config, const CameraIntrinsics& intrinsics,
                           const RecordingConfig& recording)
    : impl_(std::make_unique<Impl>(config, intrinsics, recording)) {}
NeckPipeline::~NeckPipeline() = default;
NeckPipeline::NeckPipeline(NeckPipeline&&) noexcept = default;
NeckPipeline& NeckPipeline::operator=(NeckPipeline&&) noexcept = default;

const PerceptionConfig& NeckPipeline::config() const {
  return impl_->config_;
}

void NeckPipeline::process(const RecordingFrame& frame, FrameResult& r) {
  impl_->run(frame, Impl::Pass::kLive, std::nullopt, r);
}

void NeckPipeline::estimate(const RecordingFrame& frame, FrameResult& r) {
  impl_->estimator_.keepHistory(true);
  impl_->run(frame, Impl::Pass::kEstimate, std::nullopt, r);
}

void NeckPipeline::smoothEstimates() {
  impl_->smoothed_ = impl_->smoothedEstimates();
}

void NeckPipeline::processSmoothed(const RecordingFrame& frame, std::size_t index, FrameResult& r) {
  impl_->run(frame, Impl::Pass::kGiven, impl_->smoothed_.at(index), r);
}

NeckPipeline::Impl::Impl(const PerceptionConfig& config, const CameraIntrinsics& intrinsics,
                         const RecordingConfig& recording)
    : config_(config),
      intrinsics_(intrinsics),
      rays_(intrinsics),
      recording_(recording),
      estimator_(config, recording.artery_side),
      anchor_(config.anchor_time_constant_s, config.filter_reset_s),
      mls_(config.mls_radius_m, config.mls_order),
      fast_(config),
      cylinder_(config),
      head_(config),
      max_points_(static_cast<std::size_t>(rays_.validCount())) {
  const auto n = static_cast<std::size_t>(config.traj_points);
  anchor_.reserve(n);
  for (auto* v : {&built_.skin_points_m, &built_.normals, &built_.measured_skin_m}) v->reserve(n);
  built_.poses.reserve(n);
  if (config.method == PerceptionMethod::kFast) fast_.reserve(max_points_);
  cylinder_.reserve(max_points_);
  head_points_.reserve(max_points_);
  head_crop_.exclusions_m.reserve(kReservedBodies * kHandJoints.size());
  head_crop_.robot.reserve(kReservedCapsules);
}

void NeckPipeline::Impl::prepare(FrameResult& r) const {
  auto& t = r.trajectory;
  const auto n = static_cast<std::size_t>(config_.traj_points);
  const std::size_t hands = kReservedBodies * kHandJoints.size();
  t.skin_points_m.reserve(n);
  t.normals.reserve(n);
  t.poses.reserve(n);
  t.hands_m.reserve(hands);
  r.roles.others.reserve(kReservedBodies);
  r.crop.exclusions_m.reserve(hands);
  r.crop.robot.reserve(kReservedCapsules);
  // A cloud someone else still holds (a FrameResult kept for pictures) is theirs.
  if (!r.neck_raw || r.neck_raw.use_count() > 1) r.neck_raw = std::make_shared<Cloud>();
  if (config_.method == PerceptionMethod::kFast) r.neck_raw->reserve(max_points_);
}

std::vector<std::optional<FrameEstimate>> NeckPipeline::Impl::smoothedEstimates() const {
  const auto smoothed = estimator_.smoothed();
  std::vector<std::optional<FrameEstimate>> out;
  auto next = smoothed.begin();
  for (const bool has : estimated_) out.push_back(has ? std::optional(*next++) : std::nullopt);
  return out;
}

void NeckPipeline::Impl::crop(const RecordingFrame& frame, const core::ScanFrame& scan_frame,
                              FrameResult& r) const {
  auto& crop = r.crop;
  crop.frame = scan_frame;
  crop.radius_m = config_.crop_radius_m;
  crop.x_min_m = config_.crop_x_min_m;
  crop.x_max_m = config_.crop_x_max_m;
  crop.exclusions_m = r.trajectory.hands_m;
  crop.exclusion_radius_m = config_.hand_exclusion_m;
  crop.robot = frame.robot;
  if (frame.cloud_m)
    crop.apply(*frame.cloud_m, *r.neck_raw);
  else
    crop.apply(frame.depth_mm, rays_, intrinsics_, *r.neck_raw);
  r.cropped = true;
}

void NeckPipeline::Impl::run(const RecordingFrame& frame, Pass pass,
                             const std::optional<FrameEstimate>& given, FrameResult& r) {
  Stopwatch total, watch;
  prepare(r);
  auto& t = r.trajectory;
  t.index = frame.index;
  t.timestamp_usec = frame.timestamp_usec;
  t.frame_valid = false;
  t.frame = {};
  t.origin_sigma_m = t.azimuth_sigma_rad = std::numeric_limits<double>::quiet_NaN();
  t.surface_fitted = false;
  t.skin_points_m.clear();
  t.normals.clear();
  t.poses.clear();
  r.cropped = false;
  r.neck_raw->clear();
  r.neck_smoothed.reset();
  r.fit_rms_m = 0;
  r.times = {};
  built_.clear();

  const auto finish = [&](core::InvalidReason reason, const core::ReasonDetail& detail = {}) {
    t.valid = reason == core::InvalidReason::kNone;
    t.reason = reason;
    t.reason_detail = detail;
    if (t.frame_valid) t.frame = anchor_.update(t.frame, built_.measured_skin_m, frame.timestamp_usec);
    r.times.total_ms = total.lapMs();
  };
  const auto finishBuilt = [&] {
    if (built_.valid) {
      t.skin_points_m = built_.skin_points_m;
      t.normals = built_.normals;
      t.poses = built_.poses;
    }
    finish(built_.reason, built_.detail);
  };

  selectPatient(frame.bodies, recording_.patient_body_id, config_, r.roles);
  otherHands(frame.bodies, r.roles, t.hands_m);
  const bool estimating = pass != Pass::kGiven;
  if (!r.roles.patient) {
    if (estimating) estimator_.reset(), head_.reset();
    anchor_.reset();
    if (pass == Pass::kEstimate) estimated_.push_back(false);
    return finish(core::InvalidReason::kNoPatient);
  }

  // The frame's estimate: the skeleton's prediction crops the neck, whose cylinder corrects it; or given.
  std::optional<FrameEstimate> estimate = given;
  if (estimating) {
    const Body& patient = frame.bodies[*r.roles.patient];
    std::optional<HeadRotation> head;
    if (config_.head_tracking) {
      placeHeadCrop(patient, config_, head_crop_);
      head_crop_.exclusions_m = t.hands_m;
      head_crop_.robot = frame.robot;
      if (frame.cloud_m)
        head_crop_.apply(*frame.cloud_m, head_points_);
      else
        head_crop_.apply(frame.depth_mm, rays_, intrinsics_, head_points_);
      head = head_.track(head_points_, frame.timestamp_usec);
    }
    r.times.head_ms = watch.lapMs();
    const auto predicted = estimator_.predict(patient, frame.timestamp_usec, head);
    r.times.frame_ms = watch.lapMs();
    if (pass == Pass::kEstimate) estimated_.push_back(predicted.has_value());
    if (!predicted) return finish(core::InvalidReason::kDegenerateSkeleton);
    crop(frame, predicted->frame, r);
    r.times.crop_ms = watch.lapMs();
    // Both methods: the frame is the estimate's, so that they differ only in the surface they cut.
    estimate = estimator_.correct(cylinder_.occluded(predicted->frame, frame.robot, t.hands_m)
                                      ? std::nullopt
                                      : cylinder_.fit(*r.neck_raw, predicted->frame));
    r.times.cylinder_ms = watch.lapMs();
  } else if (!estimate) {
    return finish(core::InvalidReason::kDegenerateSkeleton);
  }
  t.frame = estimate->frame;
  t.origin_sigma_m = estimate->origin_sigma_m;
  t.azimuth_sigma_rad = estimate->azimuth_sigma_rad;
  t.surface_fitted = estimate->surface;
  if (pass == Pass::kEstimate) return finish(core::InvalidReason::kOther);
  if (!(estimate->origin_sigma_m <= config_.max_origin_sigma_m))
    return finish(core::InvalidReason::kOriginUncertain,
                  {.value = estimate->origin_sigma_m, .limit = config_.max_origin_sigma_m});
  if (!(estimate->azimuth_sigma_rad <= config_.max_azimuth_sigma_rad))
    return finish(core::InvalidReason::kAzimuthUncertain,
                  {.value = estimate->azimuth_sigma_rad, .limit = config_.max_azimuth_sigma_rad});
  t.frame_valid = true;
  const core::ScanFrame& scan_frame = estimate->frame;
  if (!estimating) {
    crop(frame, scan_frame, r);
    r.times.crop_ms = watch.lapMs();
  }
  if (static_cast<int>(r.neck_raw->size()) < config_.min_neck_points)
    return finish(core::InvalidReason::kNeckOccluded,
                  {.value = static_cast<double>(r.neck_raw->size()),
                   .limit = static_cast<double>(config_.min_neck_points)});

  if (config_.method == PerceptionMethod::kFast) {
    fast_.fit(*r.neck_raw, scan_frame, built_);
    r.times.trajectory_ms = watch.lapMs();
    return finishBuilt();
  }

  const auto smoothed = mls_.smooth(*r.neck_raw);
  r.neck_smoothed = smoothed.cloud;
  r.fit_rms_m = smoothed.residual_rms_m;
  r.times.mls_ms = watch.lapMs();
  if (r.fit_rms_m > config_.max_fit_rms_m)
    return finish(core::InvalidReason::kPoorFit, {.value = r.fit_rms_m, .limit = config_.max_fit_rms_m});

  const SurfaceSlice slice = sliceSurface(*r.neck_smoothed, scan_frame);
  r.times.surface_ms = watch.lapMs();

  built_ = buildTrajectory(slice, *r.neck_smoothed, scan_frame, config_);
  r.times.trajectory_ms = watch.lapMs();
  finishBuilt();
}

}  // namespace sonopath::perception
