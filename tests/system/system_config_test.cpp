#include "sonopath/system/system_config.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "test_paths.hpp"

namespace sonopath::system {
namespace {

const std::string kDefaultYaml = std::string(test::kDataDir) + "/config/default.yaml";

std::set<std::string> leafKeys(const core::ConfigTree& tree) {
  std::set<std::string> keys;
  for (const auto& [key, value] : tree.leaves()) keys.insert(key);
  return keys;
}

// default.yaml is what the schema writes: the defaults are the section structs', in one place. After
// changing a default, a description or a key: `SONOPATH_WRITE_DEFAULT_CONFIG=1 ctest -R SystemConfig`.
TEST(SystemConfig, DefaultYamlIsWhatTheSchemaWrites) {
  const std::string generated = defaultConfigYaml();
  if (std::getenv("SONOPATH_WRITE_DEFAULT_CONFIG")) std::ofstream(kDefaultYaml) << generated;
  std::ifstream in(kDefaultYaml);
  std::stringstream shipped;
  shipped << in.rdbuf();
  EXPECT_EQ(shipped.str(), generated)
      << "data/config/default.yaml has drifted from the schema: `SONOPATH_WRITE_DEFAULT_CONFIG=1 ctest -R "
         "SystemConfig` in build/ rewrites it";
}

TEST(SystemConfig, EveryKeyOfDefaultYamlIsInTheSchemaAndViceVersa) {
  std::set<std::string> schema;
  for (const auto& k : systemConfigSchema().keys)
    EXPECT_TRUE(schema.insert(k.key).second) << k.key << " twice";
  EXPECT_EQ(leafKeys(core::ConfigTree::fromFile(kDefaultYaml)), schema);
}

// Each default reads back from the file as the struct's own value, to the last bit: the shortest text of a
// double names it alone, so the texts agree exactly when the doubles do.
TEST(SystemConfig, DefaultYamlReadsBackAsTheDefaults) {
  const auto tree = core::ConfigTree::fromFile(kDefaultYaml);
  for (const auto& k : systemConfigSchema().keys) {
    EXPECT_FALSE(k.type.empty()) << k.key;
    if (k.type == "number") {
      EXPECT_EQ(core::configNumberText(tree.getDouble(k.key, 0.0)), k.default_yaml) << k.key;
    }
  }
  EXPECT_NO_THROW((void)SystemConfig::fromConfig(tree));
}

TEST(SystemConfig, AnUnknownKeyNamesTheNearestKnownOne) {
  try {
    (void)loadSystemConfig(test::kDataDir, std::nullopt, {"perception.mls.serach_radius_m=0.5"});
    FAIL() << "a typo was accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--set perception.mls.serach_radius_m=0.5"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'perception.mls.search_radius_m'"), std::string::npos) << m;
  }
}

// Each kind of value the schema knows: a value outside its range names the key, the value and the range.
TEST(SystemConfig, AValueOutsideItsRangeNamesKeyValueAndRange) {
  const std::pair<const char*, const char*> cases[] = {
      {"perception.mls.search_radius_m=-0.5", "perception.mls.search_radius_m is -0.5; it must be > 0"},
      {"perception.trajectory.points=1", "perception.trajectory.points is 1; it must be in [2, 10000]"},
      {"task.a_ht=1.5", "task.a_ht is 1.5; it must be in (0, 1)"},
      {"navigation.blend.update_s=0", "navigation.blend.update_s is 0.0; it must be > 0"},
      {"control.max_stiffness=[630, -1]", "control.max_stiffness is [630.0, -1.0]; each number must be > 0"},
      {"robot.tool.com_m=[0, 0]", "robot.tool.com_m must hold 3 numbers, not 2"},
      {"navigation.trajectory_source=pre_scan",
       "navigation.trajectory_source is 'pre_scan'; it must be one of per_frame|prescan"},
      {"simulation.tissue.k0_N_per_m=.nan",
       "simulation.tissue.k0_N_per_m' must be finite (a finite number > 0)"},
      {"perception.mls.search_radius_m=nan",
       "perception.mls.search_radius_m' must be a number, got 'nan' (a finite number > 0)"},
  };
  for (const auto& [assignment, expected] : cases) {
    try {
      (void)SystemConfig::fromConfig(loadSystemConfig(test::kDataDir, std::nullopt, {assignment}));
      ADD_FAILURE() << assignment << " was accepted";
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(std::string("--set ") + assignment, 0), 0u) << m;
      EXPECT_NE(m.find(expected), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace sonopath::system
