#pragma once
// `sonopath campaign --episodes N --out DIR [--seed S] [--duration S] [--jobs J]`: the randomized fault
// campaign (docs/campaign.md). Episodes are independent: under an MPI launcher (`mpirun -n K`, `srun`) the
// ranks split them and rank 0 merges campaign.json and campaign.png; in every process --jobs threads run
// them. The figures depend on the seed alone, never on K or J.

#include "cli.hpp"

namespace sonopath::apps {

Command campaignCommand(CLI::App& root);

}  // namespace sonopath::apps
