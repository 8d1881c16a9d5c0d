#pragma once
// The two-machine link's settings (the config's `link` section, docs/deployment.md): which DDS Security
// keystore the nodes use and their enclaves in it. An empty keystore: the link is open (unauthenticated).

#include <string>

#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"

namespace sonopath::system {

struct LinkParams {
  std::string security_keystore;                      // empty: none (perceive/control --security DIR sets it)
  std::string camera_enclave = "/sonopath/camera";    // `perceive`'s identity in the keystore
  std::string control_enclave = "/sonopath/control";  // `control`'s

  static LinkParams fromConfig(const core::ConfigTree& tree);
  static core::ConfigSchema configSchema();
};

}  // namespace sonopath::system
