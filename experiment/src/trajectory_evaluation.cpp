#include "sonopath/experiment/trajectory_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sonopath/core/angles.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/quantile.hpp"

namespace sonopath::experiment {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

Spread spread(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {core::quantileOfSorted(v, 0.5), core::quantileOfSorted(v, 0.95), v.back()};
}

// The delay τ (ms) minimising Σ (est(t) − truth(t − τ))², truth interpolated linearly.
double bestLagMs(const std::vector<double>& t, const std::vector<double>& est,
                 const std::vector<double>& truth) {
  if (t.size() < 3) return 0.0;
  const auto truthAt = [&](double time) {
    if (time <= t.front()) return truth.front();
    if (time >= t.back()) return truth.back();
    const auto it = std::upper_bound(t.begin(), t.end(), time);
    const auto i = static_cast<std::size_t>(it - t.begin());
    const double w = (time - t[i - 1]) / (t[i] - t[i - 1]);
    return truth[i - 1] + w * (truth[i] - truth[i - 1]);
  };
  double best = 0, best_cost = std::numeric_limits<double>::infinity();
  for (int lag = -300; lag <= 300; ++lag) {
    double cost = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double d = est[i] - truthAt(t[i] - 1e-3 * lag);
      cost += d * d;
    }
    if (cost < best_cost) best_cost = cost, best = lag;
  }
  return best;
}

nlohmann::json toJson(const Spread& s) {
  return {{"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

}  // namespace

double azimuthErrorRad(const core::ScanTrajectory& e, const core::ScanFrame& truth) {
  const Eigen::Vector3d x = truth.rotation.col(0), y = truth.rotation.col(1);
  std::vector<double> angles;
  for (const auto& p : e.skin_points_m) {
    const Eigen::Vector3d d = p - truth.origin_m;
    angles.push_back(core::signedAngleAbout(x, y, d));
  }
  return std::abs(core::quantile(std::move(angles), 0.5));
}

EvaluationReport evaluateTrajectories(const std::vector<core::ScanTrajectory>& est,
                                      const sim::GroundTruth& truth) {
  if (est.size() != truth.frames.size())
    throw InputError("trajectory has " + std::to_string(est.size()) + " frames but the ground truth has " +
                     std::to_string(truth.frames.size()));
  EvaluationReport r;
  r.frames = static_cast<int>(est.size());
  std::vector<double> normal, origin, xaxis, yaxis, azimuths, pose, times, est_head, true_head;
  double sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const auto& e = est[i];
    const auto& t = truth.frames[i];
    if (e.index != t.trajectory.index) throw InputError("frame " + std::to_string(i) + ": indices differ");
    const bool visible = t.patient_present && t.trajectory_visible;
    r.truth_visible_frames += visible;
    r.valid_frames += e.valid;
    if (!e.valid) continue;
    if (!visible) {
      ++r.false_valid_frames;
      ++r.hidden_valid_frames;
      continue;
    }
    ++r.valid_visible_frames;
    const double azimuth = azimuthErrorRad(e, t.trajectory.frame);
    const double origin_m = (e.frame.origin_m - t.patient.joint(perception::JointId::kNeck)).norm();
    if (origin_m > EvaluationReport::kFalseOriginM || azimuth > EvaluationReport::kFalseAzimuthRad)
      ++r.false_valid_frames;
    azimuths.push_back(azimuth * kRadToDeg);
    times.push_back(1e-6 * static_cast<double>(e.timestamp_usec));
    est_head.push_back(e.frame.head_angle_rad * kRadToDeg);
    true_head.push_back(t.trajectory.frame.head_angle_rad * kRadToDeg);
    origin.push_back(1e3 * (e.frame.origin_m - t.patient.joint(perception::JointId::kNeck)).norm());
    xaxis.push_back(core::angleBetweenDeg(e.frame.rotation.col(0), t.trajectory.frame.rotation.col(0)));
    yaxis.push_back(core::angleBetweenDeg(e.frame.rotation.col(1), t.trajectory.frame.rotation.col(1)));
    for (std::size_t k = 0; k < e.skin_points_m.size(); ++k) {
      Eigen::Vector3d true_normal;
      const double d = t.neck.distance(e.skin_points_m[k], &true_normal);
      sum2 += d * d;
      ++n;
      r.skin_max_mm = std::max(r.skin_max_mm, 1e3 * d);
      normal.push_back(core::angleBetweenDeg(e.normals[k], true_normal));
    }
    if (e.poses.size() == t.trajectory.poses.size())
      for (std::size_t k = 0; k < e.poses.size(); ++k)
        pose.push_back(1e3 * (e.poses[k].position_m - t.trajectory.poses[k].position_m).norm());
  }
  r.skin_rms_mm = n ? 1e3 * std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
  r.normal_error_deg = spread(normal);
  r.origin_error_mm = spread(origin);
  r.x_axis_error_deg = spread(xaxis);
  r.y_axis_error_deg = spread(yaxis);
  r.azimuth_error_deg = spread(azimuths);
  r.pose_error_mm = spread(pose);
  double head2 = 0;
  for (std::size_t i = 0; i < times.size(); ++i)
    head2 += (est_head[i] - true_head[i]) * (est_head[i] - true_head[i]);
  r.head_angle_rms_deg = times.empty() ? 0.0 : std::sqrt(head2 / static_cast<double>(times.size()));
  if (!true_head.empty() && *std::max_element(true_head.begin(), true_head.end()) -
                                    *std::min_element(true_head.begin(), true_head.end()) >=
                                10.0)
    r.head_angle_lag_ms = bestLagMs(times, est_head, true_head);
  return r;
}

std::string EvaluationReport::toJson() const {
  nlohmann::json j = {
      {"frames", frames},
      {"truth_visible_frames", truth_visible_frames},
      {"valid_frames", valid_frames},
      {"valid_visible_frames", valid_visible_frames},
      {"false_valid_frames", false_valid_frames},
      {"hidden_valid_frames", hidden_valid_frames},
      {"skin_rms_mm", skin_rms_mm},
      {"skin_max_mm", skin_max_mm},
      {"normal_error_deg", experiment::toJson(normal_error_deg)},
      {"origin_error_mm", experiment::toJson(origin_error_mm)},
      {"x_axis_error_deg", experiment::toJson(x_axis_error_deg)},
      {"y_axis_error_deg", experiment::toJson(y_axis_error_deg)},
      {"azimuth_error_deg", experiment::toJson(azimuth_error_deg)},
      {"pose_error_mm", experiment::toJson(pose_error_mm)},
      {"head_angle_rms_deg", head_angle_rms_deg},
      {"head_angle_lag_ms", head_angle_lag_ms ? nlohmann::json(*head_angle_lag_ms) : nlohmann::json()}};
  return j.dump(2);
}

std::string EvaluationReport::toText() const {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  const auto row = [&](const char* name, const Spread& v, const char* unit) {
    s << "  " << name << ": median " << v.median << ", p95 " << v.p95 << ", max " << v.max << ' ' << unit
      << '\n';
  };
  s << "frames " << frames << ", truth visible " << truth_visible_frames << ", valid " << valid_frames
    << " (on visible " << valid_visible_frames << ", false valid " << false_valid_frames
    << ", of them hidden " << hidden_valid_frames << ")\n";
  s << "  skin to true surface: RMS " << skin_rms_mm << " mm, max " << skin_max_mm << " mm\n";
  row("normal error", normal_error_deg, "deg");
  row("origin error", origin_error_mm, "mm");
  row("x-axis error", x_axis_error_deg, "deg");
  row("y-axis error", y_axis_error_deg, "deg");
  row("azimuth error", azimuth_error_deg, "deg");
  row("probe position error", pose_error_mm, "mm");
  s << "  head angle: RMS error " << head_angle_rms_deg << " deg, lag ";
  if (head_angle_lag_ms)
    s << std::lround(*head_angle_lag_ms) << " ms (negative: the estimate leads)\n";
  else
    s << "n/a (head still)\n";
  return s.str();
}

}  // namespace sonopath::experiment
