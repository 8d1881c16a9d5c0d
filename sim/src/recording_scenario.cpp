#include "sonopath/sim/recording_scenario.hpp"

#include <cmath>

#include "motion_profiles.hpp"

namespace sonopath::sim {

namespace {

using detail::bump;
using detail::kDeg;
using detail::ramp;

// The doctor's hand sweeping in front of the patient's right neck and away again over [t0, t1].
Eigen::Vector3d handPass(double t, double t0, double t1) {
  const Eigen::Vector3d rest(0.25, 0.45, 1.05), over_neck(0.10, -0.10, 1.36);
  return rest + bump(t, t0, t1) * (over_neck - rest);
}

std::vector<RecordingScenario> all() {
  std::vector<RecordingScenario> s;
  s.push_back({"static", "patient sits still (breathing only), doctor at rest", 1.0, 30, breathing});
  s.push_back({"head_turn", "head turns to +40° and -40° and back (4 s period)", 4.0, 30, [](double t) {
                 auto p = breathing(t);
                 p.head_yaw_rad = 40 * kDeg * std::sin(2 * M_PI * t / 4.0);
                 return p;
               }});
  // A quick look away: 30° in the first 0.4 s (twelve frames), then held.
  s.push_back({"look_away", "head turns 30° within 0.4 s and holds it", 2.0, 30, [](double t) {
                 auto p = breathing(t);
                 p.head_yaw_rad = 30 * kDeg * ramp(t, 0.0, 0.4);
                 return p;
               }});
  s.push_back({"tilt", "patient tilts the head forward by 20° and back", 3.0, 30, [](double t) {
                 auto p = breathing(t);
                 p.neck_tilt_rad = 20 * kDeg * bump(t, 0.0, 3.0);
                 return p;
               }});
  // A seated patient sways a few centimetres: the neck base moves ≈ ±6 cm at a 4 s period.
  s.push_back({"sway", "whole-body sway: 2 cm sideways and a 3° lean (neck ±6 cm), 4 s period", 4.0, 30,
               [](double t) {
                 auto p = breathing(t);
                 const double s = std::sin(2 * M_PI * t / 4.0);
                 p.patient_offset_m += Eigen::Vector3d(0.01 * s, 0.02 * s, 0);
                 p.lean_side_rad = 3 * kDeg * s;
                 p.lean_forward_rad = 2 * kDeg * s;
                 return p;
               }});
  s.push_back({"occlusion", "the doctor's hand passes in front of the neck", 2.0, 30, [](double t) {
                 auto p = breathing(t);
                 p.doctor_hand_m = handPass(t, 0.3, 1.7);
                 return p;
               }});
  s.push_back(
      {"patient_leaves", "the patient is gone (stood up) for the middle third", 1.5, 30, [](double t) {
         auto p = breathing(t);
         p.patient_present = t < 0.5 || t >= 1.0;
         return p;
       }});
  s.push_back({"restless", "head turn, sway and a passing hand, at 15 fps (the bundled sample)", 4.0, 15,
               [](double t) {
                 auto p = breathing(t);
                 p.head_yaw_rad = 40 * kDeg * std::sin(2 * M_PI * t / 3.0) * (t < 3.0 ? 1.0 : 0.0);
                 p.patient_offset_m.y() += 0.02 * std::sin(2 * M_PI * t / 4.0);
                 p.doctor_hand_m = handPass(t, 2.9, 4.0);
                 return p;
               }});
  return s;
}

}  // namespace

PeoplePose breathing(double t) {
  PeoplePose p;
  p.patient_offset_m =
      Eigen::Vector3d(0.003 * std::sin(2 * M_PI * t / 4.0), 0, 0.002 * std::sin(2 * M_PI * t / 4.0));
  return p;
}

RecordingScenario recordingScenarioByName(const std::string& name) {
  return detail::byName(all(), name);
}

std::vector<std::string> recordingScenarioNames() {
  return detail::namesOf(all());
}

}  // namespace sonopath::sim
