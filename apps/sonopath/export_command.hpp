#pragma once
// `sonopath export REC --frame I --out cloud.ply|cloud.pcd [--colour]`: one frame's depth unprojected with
// the recording's calibration, in metres in the depth-camera frame, pixels without a return dropped.

#include "cli.hpp"

namespace sonopath::apps {

Command exportCommand(CLI::App& root);

}  // namespace sonopath::apps
