#include "sonopath/system/sensor_faults.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sonopath/core/error.hpp"

#include "sonopath/perception/ray_table.hpp"

namespace sonopath::system {

namespace {

constexpr double kWalkerHalfWidth_m = 0.20, kWalkerHalfDepth_m = 0.12;
// Where a walker is across the view (camera x) at time t: from 0.8 m left to 0.8 m right.
double walkerX(const Walker& w, double t) {
  const double s = (t - w.when.start_s) / std::max(1e-9, w.when.end_s - w.when.start_s);
  return -0.8 + 1.6 * s;
}

}  // namespace

bool SensorFaults::cameraDark(double t) const {
  return std::any_of(camera_blackouts.begin(), camera_blackouts.end(),
                     [t](const core::Interval& i) { return i.contains(t); });
}

Eigen::Vector3d SensorFaults::forceBiasAt(double t) const {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& d : bias_drifts)
    b += d.rate_N_per_s * std::clamp(t - d.when.start_s, 0.0, d.when.end_s - d.when.start_s);
  return b;
}

double SensorFaults::deliveredAt(double due_s) const {
  double at = due_s;
  for (const auto& s : perception_stalls)
    if (s.contains(at)) at = s.end_s;
  return at;
}

void SensorFaults::corrupt(control::RobotState& s, std::mt19937_64& rng) const {
  const double t = s.time_s;
  s.wrench_ext_base.head<3>() += forceBiasAt(t);
  for (const auto& g : wrench_glitches) {
    // Cycle k of the glitch covers [at + k ms, at + (k + 1) ms).
    if (t < g.at_s || t >= g.at_s + 1e-3 * g.cycles - 1e-9) continue;
    if (g.non_finite)
      s.wrench_ext_base.setConstant(std::numeric_limits<double>::quiet_NaN());
    else
      s.wrench_ext_base.head<3>() += g.force_N;
  }
  if (joint_velocity_noise_rad_per_s > 0) {
    std::normal_distribution<double> gauss(0.0, joint_velocity_noise_rad_per_s);
    for (int i = 0; i < s.dq.size(); ++i) s.dq[i] += gauss(rng);
  }
}

void SensorFaults::corrupt(perception::RecordingFrame& f, double t, double previous_s,
                           const perception::RayTable* rays) const {
  if (std::any_of(skeleton_losses.begin(), skeleton_losses.end(),
                  [t](const core::Interval& i) { return i.contains(t); }))
    f.bodies.clear();
  for (auto& body : f.bodies) {
    if (body.id != patient_body_id) continue;
    for (const auto& o : joint_outliers)
      if (o.at_s > previous_s && o.at_s <= t) body.joints_m[static_cast<std::size_t>(o.joint)] += o.offset_m;
  }
  for (const auto& w : walkers) {
    if (!w.when.contains(t)) continue;
    const double x = walkerX(w, t), z = w.distance_m;
    // Its skeleton: the patient's shape, centred in the walker's torso.
    for (const auto& body : f.bodies) {
      if (body.id != patient_body_id) continue;
      perception::Body walker = body;
      walker.id = kWalkerBodyId;
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const auto& p : body.joints_m) centre += p;
      centre /= static_cast<double>(body.joints_m.size());
      const Eigen::Vector3d shift = Eigen::Vector3d(x, centre.y(), z + kWalkerHalfDepth_m) - centre;
      for (auto& p : walker.joints_m) p += shift;
      f.bodies.push_back(walker);
      break;
    }
    if (f.depth_mm.empty()) continue;
    if (!rays) throw std::invalid_argument("SensorFaults: a walker's depth needs the camera's rays");
    // Its depth: an elliptic torso across the whole height of the view, in front of whatever is behind it.
    for (int v = 0; v < rays->height(); ++v)
      for (int u = 0; u < rays->width(); ++u) {
        if (!rays->valid(u, v)) continue;
        const double across = (rays->ray(u, v).x() * z - x) / kWalkerHalfWidth_m;
        if (std::abs(across) >= 1.0) continue;
        const double depth_m = z - kWalkerHalfDepth_m * std::sqrt(1.0 - across * across);
        auto& d = f.depth_mm.at<std::uint16_t>(v, u);
        const auto mm = static_cast<std::uint16_t>(std::lround(depth_m * 1000.0));
        if (d == 0 || d > mm) d = mm;
      }
  }
}

std::vector<FaultWindow> SensorFaults::windows() const {
  std::vector<FaultWindow> out;
  for (const auto& i : camera_blackouts) out.push_back({"camera_blackout", i});
  for (const auto& i : perception_stalls) out.push_back({"perception_stall", i});
  for (const auto& i : skeleton_losses) out.push_back({"skeleton_loss", i});
  for (const auto& w : walkers) out.push_back({"walker", w.when});
  for (const auto& d : bias_drifts) out.push_back({"bias_drift", d.when});
  return out;
}

bool SensorFaults::touchRobotState() const {
  return !wrench_glitches.empty() || !bias_drifts.empty() || joint_velocity_noise_rad_per_s > 0;
}

namespace {

// A finite number that is the whole of `s`, else fail().
template <class Fail>
double finiteNumber(const std::string& s, const Fail& fail) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    fail();
  }
  if (used != s.size() || !std::isfinite(v)) fail();
  return v;
}

}  // namespace

core::Interval parseFaultWindow(const std::string& text, const std::string& option) {
  const auto fail = [&] {
    throw UsageError(option + " '" + text +
                     "': expected START:DURATION in seconds (START >= 0, DURATION > 0)");
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) fail();
  const double start_s = finiteNumber(text.substr(0, colon), fail),
               duration_s = finiteNumber(text.substr(colon + 1), fail);
  if (start_s < 0.0 || duration_s <= 0.0) fail();
  return {start_s, start_s + duration_s};
}

BiasDrift parseBiasDrift(const std::string& text, const std::string& option) {
  const auto fail = [&] {
    throw UsageError(option + " '" + text +
                     "': expected START:DURATION:X,Y,Z (seconds, START >= 0, DURATION > 0; the rate in N/s, "
                     "base frame)");
  };
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || text.find(':') == colon) fail();
  BiasDrift d;
  try {
    d.when = parseFaultWindow(text.substr(0, colon), option);
  } catch (const UsageError&) {
    fail();  // this option's own form in the message
  }
  std::stringstream in(text.substr(colon + 1));
  int n = 0;
  for (std::string item; std::getline(in, item, ',');) {
    if (n == 3) fail();
    d.rate_N_per_s[n++] = finiteNumber(item, fail);
  }
  if (n != 3 || text.back() == ',') fail();
  return d;
}

}  // namespace sonopath::system
