#include "sonopath/perception_io/calibration_json.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/input_file.hpp"
#include "sonopath/perception_io/json_value.hpp"

namespace sonopath::perception {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& src, const std::string& what) {
  throw InputError(src + ": " + what);
}

const json& need(const json& obj, const char* key, const std::string& src, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key)) fail(src, where + ": missing field \"" + key + "\"");
  return obj.at(key);
}

std::vector<double> numbers(const json& v, std::size_t count, const std::string& src,
                            const std::string& where) {
  if (!v.is_array() || v.size() != count)
    fail(src, where + " must be an array of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      fail(src, where + " holds a non-finite or non-number");
    out.push_back(x.get<double>());
  }
  return out;
}

CameraCalibration parseCamera(const json& cam, const std::string& src, const std::string& where) {
  CameraCalibration c;
  const json& intr = need(cam, "Intrinsics", src, where);
  const std::string model =
      jsonString(need(intr, "ModelType", src, where + ".Intrinsics"), src, where + ".Intrinsics.ModelType");
  if (model != "CALIBRATION_LensDistortionModelBrownConrady")
    fail(src, where + ".Intrinsics.ModelType is '" + model + "', only Brown-Conrady is supported");
  const auto p = numbers(need(intr, "ModelParameters", src, where + ".Intrinsics"), 14, src,
                         where + ".Intrinsics.ModelParameters");
  auto& r = c.intrinsics;
  r.cx = p[0], r.cy = p[1], r.fx = p[2], r.fy = p[3];
  r.k1 = p[4], r.k2 = p[5], r.k3 = p[6], r.k4 = p[7], r.k5 = p[8], r.k6 = p[9];
  r.codx = p[10], r.cody = p[11], r.p2 = p[12], r.p1 = p[13];
  if (!(r.fx > 0 && r.fy > 0)) fail(src, where + ": focal lengths must be positive");
  // Normalised by the sensor's size: a principal point on the sensor (with room), a field of view over 5°,
  // distortion terms no lens has beyond. Larger values are no camera, and overflow the pixel arithmetic.
  static constexpr struct {
    const char* name;
    double limit;
  } kRanges[14] = {{"cx", 1.5},   {"cy", 1.5},   {"fx", 10.0}, {"fy", 10.0}, {"k1", 1e3},
                   {"k2", 1e3},   {"k3", 1e3},   {"k4", 1e3},  {"k5", 1e3},  {"k6", 1e3},
                   {"codx", 1.0}, {"cody", 1.0}, {"p2", 1.0},  {"p1", 1.0}};
  const auto text = [](double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", v);
    return std::string(s);
  };
  for (std::size_t i = 0; i < 14; ++i) {
    const double lo = i < 2 ? -0.5 : -kRanges[i].limit;
    if (!(p[i] >= lo && p[i] <= kRanges[i].limit))
      fail(src, where + ".Intrinsics.ModelParameters[" + std::to_string(i) + "] (" + kRanges[i].name +
                    ") is " + text(p[i]) + "; it must be within [" + text(lo) + ", " +
                    text(kRanges[i].limit) + "]");
  }
  const json& mr = need(cam, "MetricRadius", src, where);
  if (!mr.is_number() || !(mr.get<double>() >= 0))
    fail(src, where + ".MetricRadius must be a non-negative number");
  r.metric_radius = mr.get<double>();
  // The sensor's size in pixels (the Azure Kinect's are 1024 and 4096 wide): a bound that keeps every
  // product of them within int.
  c.sensor_width = jsonInt(need(cam, "SensorWidth", src, where), src, where + ".SensorWidth", 1, 65536);
  c.sensor_height = jsonInt(need(cam, "SensorHeight", src, where), src, where + ".SensorHeight", 1, 65536);
  const json& rt = need(cam, "Rt", src, where);
  const auto rot = numbers(need(rt, "Rotation", src, where + ".Rt"), 9, src, where + ".Rt.Rotation");
  const auto tr = numbers(need(rt, "Translation", src, where + ".Rt"), 3, src, where + ".Rt.Translation");
  for (int i = 0; i < 9; ++i) c.rotation(i / 3, i % 3) = rot[static_cast<std::size_t>(i)];
  c.translation_m = Eigen::Vector3d(tr[0], tr[1], tr[2]);
  return c;
}

}  // namespace

DeviceCalibration parseCalibrationJson(const std::string& text, const std::string& src) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse errors, and numbers out of range such as 1e999
    fail(src, std::string("malformed JSON (") + e.what() + ")");
  }
  try {
    const json& info = need(doc, "CalibrationInformation", src, "top level");
    const json& cams = need(info, "Cameras", src, "CalibrationInformation");
    if (!cams.is_array()) fail(src, "CalibrationInformation.Cameras must be an array");
    DeviceCalibration out;
    bool have_depth = false;
    for (std::size_t i = 0; i < cams.size(); ++i) {
      const std::string where = "CalibrationInformation.Cameras[" + std::to_string(i) + "]";
      const std::string loc = jsonString(need(cams[i], "Location", src, where), src, where + ".Location");
      if (loc == "CALIBRATION_CameraLocationD0") {
        out.depth = parseCamera(cams[i], src, where);
        have_depth = true;
      } else if (loc == "CALIBRATION_CameraLocationPV0") {
        out.colour = parseCamera(cams[i], src, where);
      }
    }
    if (!have_depth) fail(src, "no depth camera (Location CALIBRATION_CameraLocationD0) in Cameras");
    if (const auto md = info.find("Metadata"); md != info.end() && md->contains("SerialId"))
      out.serial = jsonString(md->at("SerialId"), src, "CalibrationInformation.Metadata.SerialId");
    return out;
  } catch (const json::exception& e) {
    fail(src, std::string("unexpected field type (") + e.what() + ")");
  }
}

DeviceCalibration readCalibrationJson(const std::string& path) {
  std::string text = readInputFile(path, "calibration file");
  while (!text.empty() && text.back() == '\0') text.pop_back();  // k4arecorder attachments end in a NUL
  return parseCalibrationJson(text, path);
}

}  // namespace sonopath::perception
