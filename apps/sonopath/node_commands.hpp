#pragma once
// The two-machine deployment (docs/deployment.md):
//   sonopath perceive --source sim|RECORDING --out DIR [--domain N]     the camera PC: camera → perception →
//                                                                        the trajectory topic
//   sonopath control --backend sim|kinematic [--scenario S] --out DIR   the robot PC: the trajectory topic →
//                                                                        the buffer → the 1 kHz loop
// over Cyclone DDS with ROS 2's names and types.

#include "cli.hpp"

namespace sonopath::apps {

Command perceiveCommand(CLI::App& root);
Command controlCommand(CLI::App& root);

}  // namespace sonopath::apps
