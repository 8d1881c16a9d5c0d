#include "sonopath/core/config_schema.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sonopath::core {
namespace {

enum class Mode { kSlow, kFast };

struct Toy {
  double radius_m = 0.02;
  int points = 100;
  bool enabled = true;
  std::string name = "panda";
  Mode mode = Mode::kSlow;
  Eigen::Vector3d offset_m = Eigen::Vector3d(0.0, 0.0, 0.15);
  std::optional<Eigen::Vector3d> region_m;
  core::Vector6d gains = core::Vector6d::Constant(1.0);
  struct Inner {
    double period_s = 0.5;
  } inner;
};

const ConfigSection<Toy>& section() {
  static const auto s =
      ConfigSection<Toy>()
          .heading("toy", "A struct with one key of each kind.")
          .number("toy.radius_m", &Toy::radius_m, ConfigRange::positive(), "a radius")
          .integer("toy.points", &Toy::points, ConfigRange::closed(2, 1000), "")
          .flag("toy.enabled", &Toy::enabled, "")
          .text("toy.name", &Toy::name, "")
          .choice<Mode>("toy.mode", &Toy::mode, {{"slow", Mode::kSlow}, {"fast", Mode::kFast}}, "")
          .vector3("toy.offset_m", &Toy::offset_m, ConfigRange::any(), "")
          .optionalVector3("toy.region_m", &Toy::region_m, "")
          .pair("toy.gains", &Toy::gains, ConfigRange::positive(), "")
          .heading("toy.inner", "a nested struct")
          .number(
              "toy.inner.period_s", [](Toy& t) -> double& { return t.inner.period_s; },
              ConfigRange::positive(), "");
  return s;
}

ConfigTree with(const std::string& assignment) {
  auto t = ConfigTree::fromString("{}\n", "toy.yaml");
  t.applyOverride(assignment);
  return t;
}

std::string errorOf(const std::string& assignment) {
  try {
    (void)section().read(with(assignment));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The schema's defaults are the struct's initializers, written as YAML.
TEST(ConfigSection, DefaultsAreTheStructsInitializers) {
  const auto schema = section().schema();
  ASSERT_EQ(schema.keys.size(), 9u);
  const auto text = [&](const std::string& key) { return schema.find(key)->default_yaml; };
  EXPECT_EQ(text("toy.radius_m"), "0.02");
  EXPECT_EQ(text("toy.points"), "100");
  EXPECT_EQ(text("toy.enabled"), "true");
  EXPECT_EQ(text("toy.name"), "panda");
  EXPECT_EQ(text("toy.mode"), "slow");
  EXPECT_EQ(text("toy.offset_m"), "[0.0, 0.0, 0.15]");
  EXPECT_EQ(text("toy.region_m"), "~");
  EXPECT_EQ(text("toy.gains"), "[1.0, 1.0]");
  EXPECT_EQ(text("toy.inner.period_s"), "0.5");
  EXPECT_EQ(schema.find("toy.points")->range, "in [2, 1000]");
  EXPECT_EQ(schema.find("toy.mode")->type, "slow|fast");
  EXPECT_EQ(schema.find("toy.missing"), nullptr);
}

// What the schema writes reads back as the defaults, each map under its heading.
TEST(ConfigSection, ItsYamlReadsBackAsTheDefaults) {
  const std::string yaml = section().schema().yaml("# toy\n");
  EXPECT_NE(yaml.find("# A struct with one key of each kind.\ntoy:\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  inner:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("# a radius (> 0)"), std::string::npos) << yaml;
  const Toy t = section().read(ConfigTree::fromString(yaml, "generated"));
  const Toy d;
  EXPECT_EQ(t.radius_m, d.radius_m);
  EXPECT_EQ(t.points, d.points);
  EXPECT_EQ(t.offset_m, d.offset_m);
  EXPECT_FALSE(t.region_m);
  EXPECT_EQ(t.gains, d.gains);
}

TEST(ConfigSection, ReadsEveryKind) {
  EXPECT_EQ(section().read(with("toy.radius_m=0.5")).radius_m, 0.5);
  EXPECT_EQ(section().read(with("toy.points=7")).points, 7);
  EXPECT_FALSE(section().read(with("toy.enabled=false")).enabled);
  EXPECT_EQ(section().read(with("toy.name=fr3")).name, "fr3");
  EXPECT_EQ(section().read(with("toy.mode=fast")).mode, Mode::kFast);
  EXPECT_EQ(section().read(with("toy.offset_m=[1, 2, 3]")).offset_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(*section().read(with("toy.region_m=[0, 0, 1]")).region_m, Eigen::Vector3d(0, 0, 1));
  const auto gains = section().read(with("toy.gains=[630, 30]")).gains;
  EXPECT_EQ(gains(2), 630.0);
  EXPECT_EQ(gains(3), 30.0);
  EXPECT_EQ(section().read(with("toy.inner.period_s=2")).inner.period_s, 2.0);
  EXPECT_EQ(section().read(with("toy.mode=~")).mode, Mode::kSlow);  // unset: the default stands
}

// Every rejection names the override, the key, the value and what it must be.
TEST(ConfigSection, RejectionsNameKeyValueAndRange) {
  EXPECT_EQ(errorOf("toy.radius_m=-1"), "--set toy.radius_m=-1: toy.radius_m is -1.0; it must be > 0");
  EXPECT_EQ(errorOf("toy.points=1"), "--set toy.points=1: toy.points is 1; it must be in [2, 1000]");
  EXPECT_EQ(errorOf("toy.points=2.5"),
            "--set toy.points=2.5: key 'toy.points' must be a whole number, got '2.5' (a whole number in [2, "
            "1000])");
  EXPECT_EQ(errorOf("toy.mode=quick"),
            "--set toy.mode=quick: toy.mode is 'quick'; it must be one of slow|fast");
  EXPECT_EQ(errorOf("toy.offset_m=[1, 2]"),
            "--set toy.offset_m=[1, 2]: toy.offset_m must hold 3 numbers, not 2");
  EXPECT_EQ(errorOf("toy.gains=[1, 0]"),
            "--set toy.gains=[1, 0]: toy.gains is [1.0, 0.0]; each number must be > 0");
  EXPECT_EQ(errorOf("toy.inner.period_s=0"),
            "--set toy.inner.period_s=0: toy.inner.period_s is 0.0; it must be > 0");
  EXPECT_EQ(errorOf("toy.radius_m=.nan"),
            "--set toy.radius_m=.nan: key 'toy.radius_m' must be finite (a finite number > 0)");
  EXPECT_EQ(errorOf("toy.enabled=maybe"),
            "--set toy.enabled=maybe: key 'toy.enabled' must be a boolean (true or false), got 'maybe'");
}

TEST(ConfigRange, SaysWhatItAllows) {
  EXPECT_EQ(ConfigRange::positive().requirement(), "> 0");
  EXPECT_EQ(ConfigRange::nonNegative().requirement(), "≥ 0");
  EXPECT_EQ(ConfigRange::closed(2, 10000).requirement(), "in [2, 10000]");
  EXPECT_EQ(ConfigRange::open(0, 1).requirement(), "in (0, 1)");
  EXPECT_EQ(ConfigRange::any().requirement(), "");
  EXPECT_TRUE(ConfigRange::positive().contains(1e-300));
  EXPECT_FALSE(ConfigRange::positive().contains(0.0));
  EXPECT_FALSE(ConfigRange::any().contains(std::nan("")));
  EXPECT_TRUE(ConfigRange::closed(2, 10000).contains(10000));
  EXPECT_FALSE(ConfigRange::open(0, 1).contains(1.0));
}

TEST(ConfigSchema, AMapWhoseKeysAreApartCannotBeWritten) {
  ConfigSchema s;
  s.keys = {
      {"a.x", "number", "1.0", "", ""}, {"b.y", "number", "1.0", "", ""}, {"a.z", "number", "1.0", "", ""}};
  EXPECT_THROW((void)s.yaml(""), std::logic_error);
}

TEST(ConfigNumberText, ShortestTextThatReadsBack) {
  EXPECT_EQ(configNumberText(0.1), "0.1");
  EXPECT_EQ(configNumberText(30.0), "30.0");
  EXPECT_EQ(configNumberText(1.4e5), "140000.0");
  EXPECT_EQ(configNumberText(6e-05), "6e-05");
  EXPECT_EQ(std::stod(configNumberText(1.0471975511965976)), 1.0471975511965976);
}

}  // namespace
}  // namespace sonopath::core
