#pragma once
// Checks that a config reader rejects each override with a ConfigError that names the override as the
// value's source and, after it, the overridden key.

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
    } catch (const ConfigError& e) {
      const std::string message = e.what(), source = "--set " + std::string(bad);
      ASSERT_EQ(message.rfind(source, 0), 0u) << message;
      EXPECT_NE(message.find(key, source.size()), std::string::npos) << message;
    }
  }
}

}  // namespace sonopath::testsupport
