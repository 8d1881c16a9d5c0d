// Per-stage cost of the reference perception pipeline on one rendered frame of the clinic scene (NFOV
// unbinned, neck at 0.85 m) beside the fast path's stages (BM_Fast*: its crop into a reused cloud, binning
// and solving, which replace MLS + surface + trajectory), and both whole pipelines from the depth image and
// skeleton to the trajectory (BM_Pipeline*: compare them as a ratio in the same run). Run:
// build/benchmarks/perception_benchmark [--benchmark_format=json]; `sonopath bench perception` measures
// the same on a recording.

#include <benchmark/benchmark.h>

#include <random>

#include "mls_smoother.hpp"
#include "neck_cylinder.hpp"
#include "scan_frame_estimator.hpp"
#include "scan_line_fit.hpp"
#include "sonopath/instrumentation/neck_cylinder_sac.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/sim/virtual_kinect.hpp"
#include "surface_slicer.hpp"
#include "trajectory_builder.hpp"

using namespace sonopath;

namespace {

// One frame, its truth-posed crop and the intermediate results each stage consumes.
struct Frame {
  perception::CameraIntrinsics intrinsics;
  cv::Mat depth;
  perception::CylinderCrop crop;
  perception::Cloud::Ptr neck;
  perception::MlsResult smoothed;
  perception::PerceptionConfig config;
  perception::Body patient;

  Frame() {
    const auto mode = perception::DepthMode::kNfovUnbinned;
    intrinsics = perception::readCalibrationJson(SONOPATH_CALIBRATION_FILE).depthIntrinsics(mode);
    sim::ClinicScene scene;
    const Eigen::Vector3d neck_w = scene.restNeck();
    const sim::VirtualKinect camera(intrinsics, mode,
                                    sim::VirtualKinect::lookAt(neck_w + Eigen::Vector3d(0.70, -0.49, 0.12),
                                                               neck_w + Eigen::Vector3d(0, 0, 0.04)));
    std::mt19937_64 rng(1);
    depth = camera.render(scene, rng);
    patient = scene.patientJoints(camera.worldFromCamera().inverse());
    crop.frame =
        *perception::scanFrameFromJoints(patient, perception::ArterySide::kRight, config.artery_angle_rad);
    crop.radius_m = config.crop_radius_m;
    crop.x_min_m = config.crop_x_min_m;
    crop.x_max_m = config.crop_x_max_m;
    neck = crop.apply(depth, perception::RayTable(intrinsics), intrinsics);
    smoothed = perception::MlsSmoother(config.mls_radius_m, config.mls_order).smooth(*neck);
  }
};

const Frame& frame() {
  static const Frame f;
  return f;
}

void BM_CylinderCrop(benchmark::State& state) {
  const auto& f = frame();
  const perception::RayTable rays(f.intrinsics);
  for (auto _ : state) benchmark::DoNotOptimize(f.crop.apply(f.depth, rays, f.intrinsics));
  state.counters["points"] = static_cast<double>(f.neck->size());
}

void BM_MlsPcl(benchmark::State& state) {
  const auto& f = frame();
  const perception::MlsSmoother mls(f.config.mls_radius_m, f.config.mls_order);
  for (auto _ : state) benchmark::DoNotOptimize(mls.smooth(*f.neck));
  state.counters["points"] = static_cast<double>(f.neck->size());
}

void BM_SurfaceAndSlice(benchmark::State& state) {
  const auto& f = frame();
  for (auto _ : state) benchmark::DoNotOptimize(perception::sliceSurface(*f.smoothed.cloud, f.crop.frame));
}

void BM_Trajectory(benchmark::State& state) {
  const auto& f = frame();
  const auto slice = perception::sliceSurface(*f.smoothed.cloud, f.crop.frame);
  for (auto _ : state)
    benchmark::DoNotOptimize(perception::buildTrajectory(slice, *f.smoothed.cloud, f.crop.frame, f.config));
}

void BM_FastCrop(benchmark::State& state) {
  const auto& f = frame();
  const perception::RayTable rays(f.intrinsics);
  perception::Cloud out;
  for (auto _ : state) {
    f.crop.apply(f.depth, rays, f.intrinsics, out);
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_FastBin(benchmark::State& state) {
  const auto& f = frame();
  perception::ScanLineFit fit(f.config);
  perception::BuiltTrajectory out;
  for (auto _ : state) benchmark::DoNotOptimize(fit.bin(*f.neck, f.crop.frame, out));
  state.counters["points"] = static_cast<double>(f.neck->size());
}

// Each iteration solves from freshly binned columns (the reweighting changes them): bin is timed apart.
void BM_FastSolve(benchmark::State& state) {
  const auto& f = frame();
  perception::ScanLineFit fit(f.config);
  perception::BuiltTrajectory out;
  for (auto _ : state) {
    state.PauseTiming();
    if (!fit.bin(*f.neck, f.crop.frame, out)) state.SkipWithError("the frame's neck does not bin");
    state.ResumeTiming();
    fit.solve(f.crop.frame, out);
    benchmark::DoNotOptimize(out.poses.data());
  }
}

// The neck's cylinder on the crop: the fast least-squares fit and PCL's RANSAC (normals included).
void BM_NeckCylinderFast(benchmark::State& state) {
  const auto& f = frame();
  perception::CylinderFit fit(f.config);
  fit.reserve(f.neck->size());
  for (auto _ : state) benchmark::DoNotOptimize(fit.fit(*f.neck, f.crop.frame));
}

void BM_NeckCylinderSac(benchmark::State& state) {
  const auto& f = frame();
  for (auto _ : state)
    benchmark::DoNotOptimize(instrumentation::fitNeckCylinderSac(*f.neck, f.crop.frame, f.config));
}

// One frame through NeckPipeline::process, from the depth image and skeleton to the trajectory; the
// timestamps advance at 30 Hz so that the filters run as on a recording.
void pipelineBenchmark(benchmark::State& state, perception::PerceptionMethod method) {
  const auto& f = frame();
  auto config = f.config;
  config.method = method;
  perception::NeckPipeline pipeline(config, f.intrinsics, perception::RecordingConfig{});
  perception::RecordingFrame in;
  in.depth_mm = f.depth;
  in.bodies = {f.patient};
  perception::FrameResult out;
  // A second of frames first: the estimate is trusted once its uncertainty has come down.
  for (int k = 0; k < 30; ++k, in.timestamp_usec += 33333) pipeline.process(in, out);
  for (auto _ : state) {
    in.timestamp_usec += 33333;
    pipeline.process(in, out);
    if (!out.trajectory.valid) state.SkipWithError("the benchmark frame gives no trajectory");
  }
}

void BM_PipelineReference(benchmark::State& state) {
  pipelineBenchmark(state, perception::PerceptionMethod::kReference);
}

void BM_PipelineFast(benchmark::State& state) {
  pipelineBenchmark(state, perception::PerceptionMethod::kFast);
}

}  // namespace

BENCHMARK(BM_CylinderCrop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MlsPcl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfaceAndSlice)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Trajectory)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastCrop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastBin)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastSolve)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeckCylinderFast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeckCylinderSac)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineFast)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
