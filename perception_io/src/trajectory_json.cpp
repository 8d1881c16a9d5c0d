#include "sonopath/perception_io/trajectory_json.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/input_file.hpp"
#include "sonopath/perception_io/json_value.hpp"
#include "sonopath/perception_io/output_file.hpp"

namespace sonopath::perception {

using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

Eigen::Vector3d toVec(const json& j, const std::string& path, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(path + ": " + where + " must be [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

// NaN where the key is missing or null.
double optionalNumber(const json& object, const char* key) {
  const auto v = object.find(key);
  return v == object.end() || v->is_null() ? std::numeric_limits<double>::quiet_NaN() : v->get<double>();
}

}  // namespace

json trajectoryFrameToJson(const core::ScanTrajectory& f) {
  json jf;
  jf["index"] = f.index;
  jf["timestamp_usec"] = f.timestamp_usec;
  jf["valid"] = f.valid;
  const auto number = [](double v) { return std::isnan(v) ? json() : json(v); };
  jf["reason"] = core::invalidReasonName(f.reason);
  if (f.reason != core::InvalidReason::kNone) {
    jf["reason_text"] = f.reasonText();
    jf["reason_detail"] = {{"x_m", number(f.reason_detail.x_m)},
                           {"value", number(f.reason_detail.value)},
                           {"limit", number(f.reason_detail.limit)}};
  }
  jf["frame_valid"] = f.frame_valid;
  json rot = json::array();
  for (int i = 0; i < 9; ++i) rot.push_back(f.frame.rotation(i / 3, i % 3));
  jf["scan_frame"] = {{"origin", vec(f.frame.origin_m)},
                      {"rotation", rot},
                      {"head_angle_rad", f.frame.head_angle_rad},
                      {"origin_sigma_m", number(f.origin_sigma_m)},
                      {"azimuth_sigma_rad", number(f.azimuth_sigma_rad)},
                      {"from_surface", f.surface_fitted}};
  jf["skin_points"] = json::array();
  jf["normals"] = json::array();
  jf["poses"] = json::array();
  jf["hands"] = json::array();
  for (const auto& h : f.hands_m) jf["hands"].push_back(vec(h));
  for (const auto& p : f.skin_points_m) jf["skin_points"].push_back(vec(p));
  for (const auto& n : f.normals) jf["normals"].push_back(vec(n));
  for (const auto& p : f.poses) {
    const auto& q = p.orientation;
    jf["poses"].push_back({{"position", vec(p.position_m)}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}});
  }
  return jf;
}

core::ScanTrajectory trajectoryFrameFromJson(const json& jf, const std::string& path) {
  try {
    core::ScanTrajectory f;
    f.index = jsonInt(jf.at("index"), path, "frames[].index");
    const std::string where = "frames[index " + std::to_string(f.index) + "]";
    f.timestamp_usec = jsonInteger(jf.at("timestamp_usec"), path, where + ".timestamp_usec");
    f.valid = jsonBool(jf.at("valid"), path, where + ".valid");
    f.reason = core::invalidReasonFromFile(jsonString(jf.at("reason"), path, where + ".reason"));
    if (f.valid && f.reason != core::InvalidReason::kNone)
      throw InputError(path + ": frame " + std::to_string(f.index) + ": valid, but with the reason '" +
                       jf.at("reason").get<std::string>() + "'");
    if (!f.valid && f.reason == core::InvalidReason::kNone) f.reason = core::InvalidReason::kOther;
    if (const auto d = jf.find("reason_detail"); d != jf.end()) {
      f.reason_detail = {optionalNumber(*d, "x_m"), optionalNumber(*d, "value"), optionalNumber(*d, "limit")};
    }
    f.frame_valid = jf.value("frame_valid", f.valid);
    const auto& sf = jf.at("scan_frame");
    f.frame.origin_m = toVec(sf.at("origin"), path, "scan_frame.origin");
    const auto& rot = sf.at("rotation");
    if (!rot.is_array() || rot.size() != 9)
      throw InputError(path + ": scan_frame.rotation must hold 9 numbers");
    for (int i = 0; i < 9; ++i)
      f.frame.rotation(i / 3, i % 3) =
          jsonNumber(rot[static_cast<std::size_t>(i)], path, where + ".scan_frame.rotation[]");
    f.frame.head_angle_rad = sf.value("head_angle_rad", 0.0);
    f.origin_sigma_m = optionalNumber(sf, "origin_sigma_m");
    f.azimuth_sigma_rad = optionalNumber(sf, "azimuth_sigma_rad");
    f.surface_fitted = sf.value("from_surface", false);
    for (const auto& p : jf.at("skin_points")) f.skin_points_m.push_back(toVec(p, path, "skin_points[]"));
    for (const auto& n : jf.at("normals")) f.normals.push_back(toVec(n, path, "normals[]"));
    if (const auto hands = jf.find("hands"); hands != jf.end())
      for (const auto& h : *hands) f.hands_m.push_back(toVec(h, path, "hands[]"));
    for (const auto& p : jf.at("poses")) {
      core::Pose pose;
      pose.position_m = toVec(p.at("position"), path, "poses[].position");
      const auto& q = p.at("quaternion");
      const auto component = [&](std::size_t k) {
        return jsonNumber(q.at(k), path, where + ".poses[].quaternion");
      };
      pose.orientation = Eigen::Quaterniond(component(0), component(1), component(2), component(3));
      f.poses.push_back(pose);
    }
    if (f.normals.size() != f.skin_points_m.size() || f.poses.size() != f.skin_points_m.size())
      throw InputError(path + ": frame " + std::to_string(f.index) +
                       ": skin_points, normals and poses differ in length");
    return f;
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed trajectory frame (" + e.what() + ")");
  }
}

void writeTrajectoryJson(const std::string& path, const std::vector<core::ScanTrajectory>& frames) {
  json doc;
  doc["units"] = "m";
  doc["frame"] = "depth_camera";
  doc["frames"] = json::array();
  for (const auto& f : frames) doc["frames"].push_back(trajectoryFrameToJson(f));
  writeOutputFile(path, doc.dump() + "\n", "trajectory file");
}

std::vector<core::ScanTrajectory> readTrajectoryJson(const std::string& path) {
  const std::string text = readInputFile(path, "trajectory file");
  std::vector<core::ScanTrajectory> out;
  try {
    const json doc = json::parse(text);
    if (doc.value("units", "") != "m") throw InputError(path + ": \"units\" must be \"m\"");
    for (const auto& jf : doc.at("frames")) out.push_back(trajectoryFrameFromJson(jf, path));
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed trajectory file (" + e.what() + ")");
  }
  return out;
}

}  // namespace sonopath::perception
