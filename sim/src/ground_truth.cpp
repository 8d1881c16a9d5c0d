#include "sonopath/sim/ground_truth.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "sonopath/core/angles.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/probe_pose.hpp"
#include "sonopath/perception_io/input_file.hpp"
#include "sonopath/perception_io/json_value.hpp"
#include "sonopath/perception_io/output_file.hpp"
#include "sonopath/perception_io/trajectory_json.hpp"

namespace sonopath::sim {

using nlohmann::json;
using perception::JointId;

TruthFrame truthFromScene(const ClinicScene& scene, const Eigen::Isometry3d& camera_from_world,
                          const TruthSettings& s) {
  TruthFrame t;
  t.patient_present = scene.pose().patient_present;
  t.patient = scene.patientJoints(camera_from_world);
  t.neck = scene.neckSurface();
  t.neck.pose = camera_from_world * t.neck.pose;

  // The frame's definition applied to the exact scene: x along the true NECK→HEAD, facing from the head
  // body's own forward axis (not from face joints), y turned by α_artery toward the scanned side.
  auto& f = t.trajectory.frame;
  const Eigen::Vector3d neck = t.patient.joint(JointId::kNeck);
  const Eigen::Vector3d x = (t.patient.joint(JointId::kHead) - neck).normalized();
  const Eigen::Vector3d head_fwd = (camera_from_world.linear() * scene.headPose().linear()).col(0);
  const Eigen::Vector3d face = (head_fwd - head_fwd.dot(x) * x).normalized();
  const double sign = s.side == perception::ArterySide::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d y =
      std::cos(s.artery_angle_rad) * face + sign * std::sin(s.artery_angle_rad) * face.cross(x);
  f.origin_m = neck;
  f.rotation.col(0) = x;
  f.rotation.col(1) = y.normalized();
  f.rotation.col(2) = x.cross(f.rotation.col(1));
  const Eigen::Vector3d torso_fwd = (camera_from_world.linear() * scene.torsoPose().linear()).col(0);
  const Eigen::Vector3d body = (torso_fwd - torso_fwd.dot(x) * x).normalized();
  f.head_angle_rad = core::signedAngleAbout(x, body, face);

  t.trajectory.valid = true;
  for (int i = 0; i < s.points; ++i) {
    const double xi = s.x_start_m + (s.x_end_m - s.x_start_m) * i / (s.points - 1);
    const auto skin = t.neck.exitPoint(f.toParent({xi, 0, 0}), f.rotation.col(1));
    if (!skin) {
      t.trajectory.valid = false;
      t.trajectory.reason = core::InvalidReason::kOutOfView;
      break;
    }
    Eigen::Vector3d n;
    t.neck.distance(*skin, &n);
    t.trajectory.skin_points_m.push_back(*skin);
    t.trajectory.normals.push_back(n);
    t.trajectory.poses.push_back(core::probePoseAt(*skin, n, x, s.depth_under_skin_m));
  }
  return t;
}

namespace {

json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d toVec(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
json mat(const Eigen::Matrix3d& m) {
  json r = json::array();
  for (int i = 0; i < 9; ++i) r.push_back(m(i / 3, i % 3));
  return r;
}
Eigen::Matrix3d toMat(const json& j) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = j.at(static_cast<std::size_t>(i)).get<double>();
  return m;
}

}  // namespace

void GroundTruth::writeFile(const std::string& path) const {
  json doc;
  doc["units"] = "m";
  doc["frame"] = "depth_camera";
  doc["scenario"] = scenario;
  doc["joint_noise_m"] = joint_noise_m;
  doc["settings"] = {{"artery_side", perception::toString(settings.side)},
                     {"artery_angle_rad", settings.artery_angle_rad},
                     {"x_start_m", settings.x_start_m},
                     {"x_end_m", settings.x_end_m},
                     {"points", settings.points},
                     {"depth_under_skin_m", settings.depth_under_skin_m}};
  doc["frames"] = json::array();
  for (const auto& f : frames) {
    json jf = perception::trajectoryFrameToJson(f.trajectory);  // the truth as trajectory.json writes a frame
    jf["patient_present"] = f.patient_present;
    jf["trajectory_visible"] = f.trajectory_visible;
    jf["patient_joints"] = json::array();
    for (const auto& p : f.patient.joints_m) jf["patient_joints"].push_back(vec(p));
    jf["neck_surface"] = {{"type", "elliptic_cylinder"},
                          {"origin", vec(f.neck.pose.translation())},
                          {"rotation", mat(f.neck.pose.linear())},
                          {"semi_lateral_m", f.neck.semi_lateral_m},
                          {"semi_ap_m", f.neck.semi_ap_m},
                          {"z_min_m", f.neck.z_min_m},
                          {"z_max_m", f.neck.z_max_m}};
    doc["frames"].push_back(std::move(jf));
  }
  perception::writeOutputFile(path, doc.dump() + "\n", "ground truth");
}

GroundTruth GroundTruth::fromFile(const std::string& path) {
  const std::string text = perception::readInputFile(path, "ground truth");
  GroundTruth gt;
  try {
    const json doc = json::parse(text);
    gt.scenario = doc.value("scenario", "");
    gt.joint_noise_m = doc.value("joint_noise_m", 0.0);
    const auto& s = doc.at("settings");
    gt.settings.side = s.at("artery_side").get<std::string>() == "left" ? perception::ArterySide::kLeft
                                                                        : perception::ArterySide::kRight;
    gt.settings.artery_angle_rad = s.at("artery_angle_rad").get<double>();
    gt.settings.x_start_m = s.at("x_start_m").get<double>();
    gt.settings.x_end_m = s.at("x_end_m").get<double>();
    gt.settings.points = perception::jsonInt(s.at("points"), path, "settings.points", 2, 10000);
    gt.settings.depth_under_skin_m = s.at("depth_under_skin_m").get<double>();
    for (const auto& jf : doc.at("frames")) {
      TruthFrame f;
      f.patient_present = jf.at("patient_present").get<bool>();
      f.trajectory_visible = jf.at("trajectory_visible").get<bool>();
      const auto& joints = jf.at("patient_joints");
      for (int j = 0; j < perception::kJointCount; ++j)
        f.patient.joints_m[static_cast<std::size_t>(j)] = toVec(joints.at(static_cast<std::size_t>(j)));
      const auto& n = jf.at("neck_surface");
      f.neck.pose = Eigen::Isometry3d::Identity();
      f.neck.pose.translation() = toVec(n.at("origin"));
      f.neck.pose.linear() = toMat(n.at("rotation"));
      f.neck.semi_lateral_m = n.at("semi_lateral_m").get<double>();
      f.neck.semi_ap_m = n.at("semi_ap_m").get<double>();
      f.neck.z_min_m = n.at("z_min_m").get<double>();
      f.neck.z_max_m = n.at("z_max_m").get<double>();
      f.trajectory = perception::trajectoryFrameFromJson(jf, path);
      gt.frames.push_back(std::move(f));
    }
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed ground truth (" + e.what() + ")");
  }
  return gt;
}

}  // namespace sonopath::sim
