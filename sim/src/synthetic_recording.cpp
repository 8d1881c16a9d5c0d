#include "sonopath/sim/synthetic_recording.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "sonopath/core/error.hpp"
#include "sonopath/core/random_vector.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception_io/body_tracking_json.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/perception_io/recording_yaml.hpp"
#include "sonopath/sim/ground_truth.hpp"
#include "sonopath/sim/recording_scenario.hpp"

namespace fs = std::filesystem;

namespace sonopath::sim {

SynthSummary writeSyntheticRecording(const SynthOptions& o, const std::function<void(int, int)>& progress) {
  const RecordingScenario scenario = recordingScenarioByName(o.scenario);
  const auto calibration = perception::readCalibrationJson(o.calibration_path);
  perception::RecordingConfig rec;
  rec.artery_side = o.side;
  rec.depth_mode = o.depth_mode;
  rec.patient_body_id = ClinicScene::kPatientBodyId;
  const auto intrinsics = calibration.depthIntrinsics(rec.depth_mode);

  ClinicScene scene;
  const VirtualKinect camera(intrinsics, rec.depth_mode, o.camera.worldFromCamera(scene.restNeck(), o.side),
                             o.depth_noise);
  const Eigen::Isometry3d camera_from_world = camera.worldFromCamera().inverse();

  fs::create_directories(fs::path(o.out_dir) / "depth");
  fs::copy_file(o.calibration_path, fs::path(o.out_dir) / "calibration.json",
                fs::copy_options::overwrite_existing);
  perception::writeRecordingYaml((fs::path(o.out_dir) / "recording.yaml").string(), rec);

  int frames = static_cast<int>(std::floor(scenario.duration_s * scenario.fps + 1e-9));
  if (o.max_frames > 0) frames = std::min(frames, o.max_frames);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto jitter = [&](perception::Body b) {
    for (auto& p : b.joints_m) p += o.joint_noise_m * core::randomVector3(gauss, rng);
    return b;
  };

  GroundTruth truth;
  truth.scenario = scenario.name;
  truth.settings.side = o.side;
  truth.joint_noise_m = o.joint_noise_m;
  std::vector<perception::BodyFrame> bodies;
  SynthSummary summary;
  constexpr std::int64_t kStartUsec = 1'000'000;  // device clock of the first frame
  for (int i = 0; i < frames; ++i) {
    const double t = i / scenario.fps;
    scene.setPose(scenario.pose(t));
    const cv::Mat depth = camera.render(scene, rng);
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    const auto png = (fs::path(o.out_dir) / "depth" / name).string();
    if (!cv::imwrite(png, depth, {cv::IMWRITE_PNG_COMPRESSION, 9}))
      throw InputError(png + ": cannot write depth image");

    perception::BodyFrame bf;
    bf.frame_id = i;
    bf.timestamp_usec = kStartUsec + static_cast<std::int64_t>(std::llround(t * 1e6));
    if (scene.pose().patient_present) bf.bodies.push_back(jitter(scene.patientJoints(camera_from_world)));
    if (scene.pose().doctor_present) bf.bodies.push_back(jitter(scene.doctorJoints(camera_from_world)));
    bodies.push_back(bf);

    TruthFrame tf = truthFromScene(scene, camera_from_world, truth.settings);
    tf.trajectory.index = i;
    tf.trajectory.timestamp_usec = bf.timestamp_usec;
    tf.trajectory_visible = tf.patient_present && tf.trajectory.valid;
    const auto& world_from_camera = camera.worldFromCamera();
    for (std::size_t k = 0; k < tf.trajectory.skin_points_m.size() && tf.trajectory_visible; ++k)
      tf.trajectory_visible = camera.measures(scene, world_from_camera * tf.trajectory.skin_points_m[k],
                                              world_from_camera.linear() * tf.trajectory.normals[k]);
    summary.absent_frames += tf.patient_present ? 0 : 1;
    summary.occluded_frames += tf.patient_present && !tf.trajectory_visible ? 1 : 0;
    truth.frames.push_back(std::move(tf));
    if (progress) progress(i + 1, frames);
  }
  perception::writeBodyTrackingJson((fs::path(o.out_dir) / "body_tracking.json").string(), bodies,
                                    "sonopath synth --scenario " + scenario.name);
  truth.writeFile((fs::path(o.out_dir) / "ground_truth.json").string());
  summary.frames = frames;
  return summary;
}

}  // namespace sonopath::sim
