#pragma once
// `sonopath model`: the robot model at one state, for checking a robot description.

#include "cli.hpp"

namespace sonopath::apps {

Command modelCommand(CLI::App& root);

}  // namespace sonopath::apps
