#pragma once
// `sonopath model`: the robot model at one state, for checking a robot description.

namespace sonopath::apps {

int modelCommand(int argc, char** argv);

}  // namespace sonopath::apps
