// Reads a calibration and the robot description through the installed libraries and checks them.
#include <cmath>
#include <cstdio>
#include <string>

#include "sonopath/control/robot_model.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception_io/calibration_json.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string share = argv[1];  // <prefix>/share/sonopath
  const auto intr = sonopath::perception::readCalibrationJson(
                        share + "/calibration/azure-kinect-calibration-001514394512.json")
                        .depthIntrinsics(sonopath::perception::DepthMode::kNfovUnbinned);
  std::printf("consumer: fx %.3f fy %.3f cx %.3f cy %.3f\n", intr.fx(), intr.fy(), intr.cx(), intr.cy());
  const auto robot = sonopath::control::RobotModel::fromUrdf(share + "/robots/panda.urdf", {});
  sonopath::core::JointVector home;
  home << 0, 0, 0, -M_PI / 2, 0, M_PI / 2, -M_PI / 4;
  const Eigen::Vector3d flange = robot.flangePose(home).translation();
  std::printf("consumer: flange at home (%.4f, %.4f, %.4f) m\n", flange.x(), flange.y(), flange.z());
  return std::abs(intr.fx() - 504.608) < 1e-3 && std::abs(flange.x() - 0.5545) < 1e-4 ? 0 : 1;
}
