#pragma once
// `sonopath model` (the robot model at one state, for checking a robot description) and `sonopath bench
// controller` (the 1 kHz cycle's time and heap allocations per step).

namespace sonopath::apps {

int modelCommand(int argc, char** argv);
int benchCommand(int argc, char** argv);

}  // namespace sonopath::apps
