#include "sonopath/perception_io/body_tracking_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/input_file.hpp"
#include "sonopath/perception_io/json_value.hpp"
#include "sonopath/perception_io/output_file.hpp"

namespace sonopath::perception {

using nlohmann::json;

namespace {

constexpr double kMmToM = 1e-3;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

const json& field(const json& obj, const char* key, const std::string& path, const std::string& where) {
  if (!obj.is_object()) fail(path, where + " is not an object");
  const auto it = obj.find(key);
  if (it == obj.end()) fail(path, where + ": missing field \"" + key + "\"");
  return *it;
}

Body parseBody(const json& jb, const std::string& path, const std::string& where) {
  Body body;
  body.id = jsonInt(field(jb, "body_id", path, where), path, where + ".body_id");
  const json& joints = field(jb, "joint_positions", path, where);
  if (!joints.is_array() || joints.size() != kJointCount)
    fail(path, where + ".joint_positions must hold " + std::to_string(kJointCount) + " joints, has " +
                   (joints.is_array() ? std::to_string(joints.size()) : std::string("no array")));
  for (int j = 0; j < kJointCount; ++j) {
    const json& p = joints[static_cast<std::size_t>(j)];
    const std::string jw = where + ".joint_positions[" + std::to_string(j) + "] (" +
                           std::string(kJointNames[static_cast<std::size_t>(j)]) + ")";
    if (!p.is_array() || p.size() != 3) fail(path, jw + " must be [x, y, z]");
    for (int k = 0; k < 3; ++k) {
      const json& c = p[static_cast<std::size_t>(k)];
      // nlohmann parses the non-standard tokens NaN/Infinity as errors; null is how writers often emit NaN.
      if (!c.is_number()) fail(path, jw + " coordinate " + std::to_string(k) + " is not a number");
      const double v = c.get<double>();
      if (!std::isfinite(v)) fail(path, jw + " coordinate " + std::to_string(k) + " is not finite");
      body.joints_m[static_cast<std::size_t>(j)][k] = v * kMmToM;
    }
  }
  return body;
}

}  // namespace

std::vector<BodyFrame> readBodyTrackingJson(const std::string& path) {
  const std::string text = readInputFile(path, "body-tracking file");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse errors, and numbers out of range such as 1e999
    fail(path, std::string("malformed JSON (") + e.what() + ")");
  }
  const json& frames = field(doc, "frames", path, "top level");
  if (!frames.is_array()) fail(path, "\"frames\" must be an array");
  if (const auto names = doc.find("joint_names"); names != doc.end()) {
    if (!names->is_array() || names->size() != kJointCount)
      fail(path, "\"joint_names\" must list " + std::to_string(kJointCount) + " joints");
  }
  std::vector<BodyFrame> out;
  out.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string where = "frames[" + std::to_string(i) + "]";
    const json& jf = frames[i];
    BodyFrame frame;
    frame.frame_id = jsonInt(field(jf, "frame_id", path, where), path, where + ".frame_id");
    frame.timestamp_usec =
        jsonInteger(field(jf, "timestamp_usec", path, where), path, where + ".timestamp_usec");
    // A device clock from 0 (the camera's start) to 2⁵³ µs (285 years): time differences cannot overflow.
    constexpr std::int64_t kMaxUsec = std::int64_t{1} << 53;
    if (frame.timestamp_usec < 0 || frame.timestamp_usec > kMaxUsec)
      fail(path, where + ".timestamp_usec is " + std::to_string(frame.timestamp_usec) +
                     "; it must be within [0, 2^53]");
    const json& bodies = field(jf, "bodies", path, where);
    if (!bodies.is_array()) fail(path, where + ".bodies must be an array");
    if (const auto nb = jf.find("num_bodies"); nb != jf.end()) {
      if (jsonInteger(*nb, path, where + ".num_bodies") != static_cast<std::int64_t>(bodies.size()))
        fail(path, where + ".num_bodies does not match the number of bodies");
    }
    for (std::size_t b = 0; b < bodies.size(); ++b)
      frame.bodies.push_back(parseBody(bodies[b], path, where + ".bodies[" + std::to_string(b) + "]"));
    if (!out.empty() && frame.timestamp_usec < out.back().timestamp_usec)
      fail(path, where + ".timestamp_usec goes backwards");
    out.push_back(std::move(frame));
  }
  return out;
}

void writeBodyTrackingJson(const std::string& path, const std::vector<BodyFrame>& frames,
                           const std::string& source_file) {
  json doc;
  doc["joint_names"] = json::array();
  for (const auto& n : kJointNames) doc["joint_names"].push_back(std::string(n));
  doc["bone_list"] = json::array();
  for (int j = 1; j < kJointCount; ++j)
    doc["bone_list"].push_back({std::string(kJointNames[static_cast<std::size_t>(kJointParents[j])]),
                                std::string(kJointNames[static_cast<std::size_t>(j)])});
  doc["k4abt_sdk_version"] = "sonopath-synth";
  doc["source_file"] = source_file;
  doc["frames"] = json::array();
  for (const auto& f : frames) {
    json jf;
    jf["frame_id"] = f.frame_id;
    jf["timestamp_usec"] = f.timestamp_usec;
    jf["num_bodies"] = f.bodies.size();
    jf["bodies"] = json::array();
    for (const auto& b : f.bodies) {
      json jb;
      jb["body_id"] = b.id;
      jb["joint_positions"] = json::array();
      for (const auto& p : b.joints_m)
        jb["joint_positions"].push_back({p.x() * 1e3, p.y() * 1e3, p.z() * 1e3});
      jf["bodies"].push_back(std::move(jb));
    }
    doc["frames"].push_back(std::move(jf));
  }
  writeOutputFile(path, doc.dump(1) + "\n", "body-tracking file");
}

}  // namespace sonopath::perception
