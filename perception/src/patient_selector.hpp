#pragma once
// Which tracked body is the patient, and which are the others (the doctor): a_h uses the others' hands.

#include <optional>
#include <vector>

#include "sonopath/perception/body.hpp"
#include "sonopath/perception/perception_config.hpp"

namespace sonopath::perception {

// With a configured body id, that body (or none when it is absent). Otherwise the body whose NECK is nearest
// the scan region, or nearest the optical axis when no region is configured.
// Fills `roles`, reusing its storage.
void selectPatient(const std::vector<Body>& bodies, const std::optional<int>& patient_body_id,
                   const PerceptionConfig& config, BodyRoles& roles);
inline BodyRoles selectPatient(const std::vector<Body>& bodies, const std::optional<int>& patient_body_id,
                               const PerceptionConfig& config) {
  BodyRoles roles;
  selectPatient(bodies, patient_body_id, config, roles);
  return roles;
}

// Hand, hand-tip and thumb joints of every non-patient body, for a_h, into `hands` (cleared first).
void otherHands(const std::vector<Body>& bodies, const BodyRoles& roles, std::vector<Eigen::Vector3d>& hands);
inline std::vector<Eigen::Vector3d> otherHands(const std::vector<Body>& bodies, const BodyRoles& roles) {
  std::vector<Eigen::Vector3d> hands;
  otherHands(bodies, roles, hands);
  return hands;
}

}  // namespace sonopath::perception
