#pragma once
// `sonopath simulate --scenario NAME --out DIR [--seed S] [--duration S]`: the closed loop in MuJoCo
// (sim/closed_loop.hpp); writes log.csv, summary.json and timeline.png.

namespace sonopath::apps {

int simulateCommand(int argc, char** argv);

}  // namespace sonopath::apps
