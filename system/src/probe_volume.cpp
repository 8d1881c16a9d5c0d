#include "sonopath/system/probe_volume.hpp"

namespace sonopath::system {

std::vector<perception::ExclusionCapsule> probeVolume(const control::ToolParams& tool, double margin_m) {
  // The probe lies along −axis from the TCP, its foremost point.
  const Eigen::Vector3d axis = tool.tcp_m.normalized();
  const Eigen::Vector3d tip = -kProbeTipRadius_m * axis;
  return {{tip, tip, kProbeTipRadius_m + margin_m},
          {-(kProbeTipRadius_m + kProbeHousingRadius_m) * axis, -(1.0 - kProbeHousingStart) * tool.tcp_m,
           kProbeHousingRadius_m + margin_m}};
}

std::vector<perception::ExclusionCapsule> placeVolume(const std::vector<perception::ExclusionCapsule>& volume,
                                                      const Eigen::Isometry3d& camera_from_tcp) {
  std::vector<perception::ExclusionCapsule> out;
  out.reserve(volume.size());
  for (auto part : volume) {
    part.a_m = camera_from_tcp * part.a_m;
    part.b_m = camera_from_tcp * part.b_m;
    out.push_back(part);
  }
  return out;
}

}  // namespace sonopath::system
