#include "patient_selector.hpp"

#include <limits>

namespace sonopath::perception {

void selectPatient(const std::vector<Body>& bodies, const std::optional<int>& patient_body_id,
                   const PerceptionConfig& config, BodyRoles& roles) {
  roles.patient.reset();
  roles.others.clear();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3d& neck = bodies[i].joint(JointId::kNeck);
    double score;
    if (patient_body_id)
      score = bodies[i].id == *patient_body_id ? 0.0 : std::numeric_limits<double>::infinity();
    else if (config.scan_region_m)
      score = (neck - *config.scan_region_m).norm();
    else
      score = neck.head<2>().norm() / std::max(neck.z(), 1e-3);  // tangent of the angle off the optical axis
    if (score < best) {
      best = score;
      roles.patient = i;
    }
  }
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (!roles.patient || i != *roles.patient) roles.others.push_back(i);
}

void otherHands(const std::vector<Body>& bodies, const BodyRoles& roles,
                std::vector<Eigen::Vector3d>& hands) {
  hands.clear();
  for (auto i : roles.others)
    for (auto j : kHandJoints) hands.push_back(bodies[i].joint(j));
}

}  // namespace sonopath::perception
