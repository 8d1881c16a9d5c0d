#pragma once
// Checks that a config reader rejects each override with a core::ConfigError naming the overridden key.

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "sonopath/core/config_tree.hpp"

namespace sonopath::testsupport {

template <typename Reader>
void expectEachOverrideRejectedNamingItsKey(Reader read, std::initializer_list<const char*> overrides) {
  for (const char* bad : overrides) {
    auto tree = core::ConfigTree::fromString("{}\n", "test.yaml");
    tree.applyOverride(bad);
    const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
    try {
      read(tree);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace sonopath::testsupport
