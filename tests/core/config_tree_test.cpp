#include "sonopath/core/config_tree.hpp"

#include <gtest/gtest.h>

using sonopath::ConfigError;
using sonopath::core::ConfigTree;

TEST(ConfigTree, ReadsNestedKeysAndFallsBack) {
  const auto t = ConfigTree::fromString("a:\n  b: 2.5\n  n: 3\n  s: hi\n  l: [1, 2, 3]\n", "test.yaml");
  EXPECT_DOUBLE_EQ(t.getDouble("a.b", 0), 2.5);
  EXPECT_EQ(t.getInt("a.n", 0), 3);
  EXPECT_EQ(t.getString("a.s", ""), "hi");
  EXPECT_EQ(*t.getDoubles("a.l"), (std::vector<double>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(t.getDouble("a.missing", 7.0), 7.0);
  EXPECT_FALSE(t.has("x.y"));
  EXPECT_TRUE(t.has("a.b"));
}

TEST(ConfigTree, LeavesAreEveryValueInTheFilesOrderWithOverrides) {
  auto t =
      ConfigTree::fromString("z: 1\na:\n  b: 2.5\n  l: [1, 2]\n  none: ~\n  c:\n    d: hi\n", "test.yaml");
  t.applyOverride("a.c.e=false");
  using Leaves = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(t.leaves(), (Leaves{{"z", "1"},
                                {"a.b", "2.5"},
                                {"a.l", "[1, 2]"},
                                {"a.none", "~"},
                                {"a.c.d", "hi"},
                                {"a.c.e", "false"}}));
}

TEST(ConfigTree, LookupsDoNotChangeTheTree) {
  // yaml-cpp's operator= writes through node handles: a careless walk would overwrite "a" with "a.b".
  const auto t = ConfigTree::fromString("a:\n  b: 1\n  c: 2\n", "test.yaml");
  EXPECT_EQ(t.getInt("a.b", 0), 1);
  EXPECT_EQ(t.getInt("a.c", 0), 2);
  EXPECT_EQ(t.getInt("a.b", 0), 1);
}

TEST(ConfigTree, OverridesReplaceAndCreateKeys) {
  auto t = ConfigTree::fromString("a:\n  b: 1\n  c: 2\n", "test.yaml");
  t.applyOverride("a.b=5");
  t.applyOverride("x.y.z=[4, 5]");
  EXPECT_EQ(t.getInt("a.b", 0), 5);
  EXPECT_EQ(t.getInt("a.c", 0), 2);  // siblings survive
  EXPECT_EQ(t.getDoubles("x.y.z")->size(), 2u);
}

TEST(ConfigTree, ErrorsNameTheSourceKeyAndValue) {
  auto t = ConfigTree::fromString("a:\n  b: text\n", "my.yaml");
  try {
    t.getDouble("a.b", 0);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("my.yaml"), std::string::npos);
    EXPECT_NE(m.find("a.b"), std::string::npos);
    EXPECT_NE(m.find("text"), std::string::npos);
  }
  EXPECT_THROW(t.applyOverride("novalue"), ConfigError);
  EXPECT_THROW(t.applyOverride("a..b=1"), ConfigError);
  EXPECT_THROW(ConfigTree::fromString("- 1\n- 2\n", "list.yaml"), ConfigError);
  EXPECT_THROW(ConfigTree::fromString("a: [1, 2\n", "broken.yaml"), ConfigError);
  EXPECT_THROW(ConfigTree::fromFile("/nonexistent/sonopath.yaml"), ConfigError);
  try {
    ConfigTree::fromFile("/tmp");  // a directory
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp: cannot open config file (it is a directory)"),
              std::string::npos);
  }
  t.applyOverride("q=.nan");
  EXPECT_THROW(t.getDouble("q", 1.0), ConfigError);
}

// An error about a value set on the command line names that override, not the file under it.
TEST(ConfigTree, ErrorsNameTheOverrideThatSetTheValue) {
  auto t = ConfigTree::fromString("a:\n  b: 1\n  c: 2\n", "base.yaml");
  t.applyOverride("a.b=oops");
  const auto message = [&](const std::string& key) {
    try {
      t.getDouble(key, 0);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("a.b"), "--set a.b=oops: key 'a.b' must be a number, got 'oops'");
  EXPECT_EQ(t.sourceOf("a.c"), "base.yaml");
  t.applyOverride("a={b: 1, c: x}");  // a map above the key
  EXPECT_EQ(message("a.c"), "--set a={b: 1, c: x}: key 'a.c' must be a number, got 'x'");
  EXPECT_EQ(t.sourceOfAny({"z", "a.b"}), "--set a={b: 1, c: x}");
  EXPECT_EQ(t.sourceOf("ab"), "base.yaml");  // a prefix of the name is not a map above it
  const ConfigTree copy = t;
  EXPECT_EQ(copy.sourceOf("a.b"), t.sourceOf("a.b"));
}

// Keys are checked against a schema (the CLI's is the one the config schema writes): a typo in a file or an
// override is an error naming where it came from and the nearest known key; a section where a value belongs
// is one too.
TEST(ConfigTree, UnknownKeysAreErrorsWithTheNearestKnownKey) {
  const auto schema = ConfigTree::fromString(
      "mls:\n  search_radius_m: 0.02\n  polynomial_order: 2\nn: 3\nmethod: ~\n", "schema");
  const auto message = [&](const ConfigTree& t) -> std::string {
    try {
      t.checkKeysAgainst(schema);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  auto ok = ConfigTree::fromString("mls:\n  search_radius_m: 0.03\n", "user.yaml");
  ok.applyOverride("n=4");
  ok.applyOverride("method=fast");  // a key the schema lists unset (~) is known
  EXPECT_EQ(message(ok), "");
  EXPECT_FALSE(schema.has("method"));
  EXPECT_EQ(schema.getString("method", "reference"), "reference");
  EXPECT_EQ(message(ConfigTree::fromString("mls:\n  serach_radius_m: 0.03\n", "user.yaml")),
            "user.yaml: unknown key 'mls.serach_radius_m' (did you mean 'mls.search_radius_m'?)");
  auto typo = ok;
  typo.applyOverride("mls.polynomial_ordr=3");
  EXPECT_EQ(message(typo),
            "--set mls.polynomial_ordr=3: unknown key 'mls.polynomial_ordr' (did you mean "
            "'mls.polynomial_order'?)");
  EXPECT_EQ(message(ConfigTree::fromString("n:\n  a: 1\n", "user.yaml")),
            "user.yaml: 'n' takes a value, not a section");
  EXPECT_EQ(message(ConfigTree::fromString("mls: 3\n", "user.yaml")),
            "user.yaml: 'mls' is a section (mls.*), not a value");
  auto flattened = ok;
  flattened.applyOverride("mls=0.02");
  EXPECT_EQ(message(flattened), "--set mls=0.02: 'mls' is a section (mls.*), not a value");
  EXPECT_EQ(message(ConfigTree::fromString("mls:\nn: 2\n", "user.yaml")), "");  // an empty section
}

// Every key is a name the dotted lookups can reach; one that is not (a list or mapping used as a key, an
// empty key, "a.b" written as one key) would be silently ignored, so it is an error naming where it is.
TEST(ConfigTree, KeysThatNoLookupCouldReachAreErrors) {
  const auto message = [](const std::string& yaml, const std::string& assignment = "") -> std::string {
    try {
      auto tree = ConfigTree::fromString(yaml, "user.yaml");
      if (!assignment.empty()) tree.applyOverride(assignment);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message("? [a, b]\n: 1\n"), "user.yaml: a key at the top level is a list; keys must be names");
  EXPECT_EQ(message("mls:\n  {a: 1}: 2\n"), "user.yaml: a key under 'mls.' is a mapping; keys must be names");
  EXPECT_EQ(message("mls:\n  ~: 2\n"), "user.yaml: a key under 'mls.' is a null; keys must be names");
  EXPECT_EQ(message("task.duration_s: 5\n"),
            "user.yaml: key 'task.duration_s' has a '.'; nest it as sections");
  EXPECT_EQ(message("mls:\n  '': 2\n"), "user.yaml: key 'mls.' is empty");
  EXPECT_EQ(message("list: [{[1]: 2}]\n"), "user.yaml: a key under 'list.' is a list; keys must be names");
  EXPECT_EQ(message("", "mls={a.b: 1}"), "--set mls={a.b: 1}: key 'mls.a.b' has a '.'; nest it as sections");
  EXPECT_EQ(message("mls:\n  a: 1\n", "mls.b=2"), "");
}

// Aliases share a node, so a small document can name a huge tree; it is refused before any walk of it.
TEST(ConfigTree, AnAliasBombIsRefused) {
  std::string yaml = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int level = 1; level < 8; ++level) {
    const std::string below = "*a" + std::to_string(level - 1);
    yaml += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) yaml += (i ? ", " : "") + below;
    yaml += "]\n";
  }
  try {
    (void)ConfigTree::fromString(yaml, "bomb.yaml");
    ADD_FAILURE() << "a document of 10^8 values was read";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "bomb.yaml: more than 100000 values (aliases counted each time)");
  }
}

// `--set key=` would read as null, which every getter takes for "not given": the default, without a word.
TEST(ConfigTree, AnEmptyOverrideValueIsRefused) {
  auto t = ConfigTree::fromString("mls:\n  search_radius_m: 0.02\n", "default.yaml");
  for (const char* assignment : {"mls.search_radius_m=", "mls.search_radius_m=  "}) {
    try {
      t.applyOverride(assignment);
      FAIL() << assignment;
    } catch (const ConfigError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find("--set "), 0u) << message;
      EXPECT_NE(message.find(assignment), std::string::npos) << message;
      EXPECT_NE(message.find(": no value after '='"), std::string::npos) << message;
    }
  }
  EXPECT_DOUBLE_EQ(t.getDouble("mls.search_radius_m", 0), 0.02);  // untouched
}

// An override that creates a section the schema lacks is blamed on the override, not on the file.
TEST(ConfigTree, AnUnknownSectionIsBlamedOnTheOverrideThatMadeIt) {
  const auto schema = ConfigTree::fromString("mls:\n  search_radius_m: 0.02\n", "schema");
  auto t = ConfigTree::fromString("mls:\n  search_radius_m: 0.02\n", "default.yaml");
  t.applyOverride("mlss.search_radius_m=0.5");
  try {
    t.checkKeysAgainst(schema);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set mlss.search_radius_m=0.5: unknown key 'mlss'"),
              std::string::npos)
        << e.what();
  }
}
