#pragma once
// `sonopath config --dump`: the effective system config, each value with where it came from.

namespace sonopath::apps {

int configCommand(int argc, char** argv);

}  // namespace sonopath::apps
