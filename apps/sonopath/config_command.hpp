#pragma once
// `sonopath config --dump`: the effective system config, each value with where it came from.

#include "cli.hpp"

namespace sonopath::apps {

Command configCommand(CLI::App& root);

}  // namespace sonopath::apps
