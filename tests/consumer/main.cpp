// Reads a calibration through the installed library and checks the NFOV intrinsics.
#include <cmath>
#include <cstdio>

#include "sonopath/perception/device_calibration.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto intr = sonopath::perception::DeviceCalibration::fromFile(argv[1]).depthIntrinsics(
      sonopath::perception::DepthMode::kNfovUnbinned);
  std::printf("consumer: fx %.3f fy %.3f cx %.3f cy %.3f\n", intr.fx(), intr.fy(), intr.cx(), intr.cy());
  return std::abs(intr.fx() - 504.608) < 1e-3 ? 0 : 1;
}
