#pragma once
// One YAML configuration for the whole system, with command-line overrides ("a.b.c=value").
// Set-up code only: lookups throw ConfigError naming the source file, the key and the offending value.
// `key: ~` (null) names a key and leaves it unset: lookups fall back to their default.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sonopath/core/error.hpp"

namespace sonopath::core {

class ConfigTree {
 public:
  ConfigTree();  // empty tree: every lookup falls back to its default
  ~ConfigTree();
  ConfigTree(const ConfigTree&);
  ConfigTree& operator=(const ConfigTree&);
  ConfigTree(ConfigTree&&) noexcept;
  ConfigTree& operator=(ConfigTree&&) noexcept;

  static ConfigTree fromFile(const std::string& path);
  static ConfigTree fromString(const std::string& yaml, const std::string& source_name);

  // "perception.mls.search_radius_m=0.02"; the value is parsed as YAML (so lists "[1,2,3]" work).
  void applyOverride(const std::string& assignment);

  // Every key of this tree (its file's and its overrides') is one that `schema` has — a section where the
  // schema has a section — or ConfigError naming the key, where it came from and the schema's nearest key.
  void checkKeysAgainst(const ConfigTree& schema) const;

  // Every value of the tree (scalars, lists and `~`), as its dotted key and its YAML text, in the file's
  // order.
  std::vector<std::pair<std::string, std::string>> leaves() const;

  bool has(const std::string& dotted_key) const;
  double getDouble(const std::string& dotted_key, double fallback) const;
  int getInt(const std::string& dotted_key, int fallback) const;
  bool getBool(const std::string& dotted_key, bool fallback) const;
  std::string getString(const std::string& dotted_key, const std::string& fallback) const;
  std::optional<std::vector<double>> getDoubles(const std::string& dotted_key) const;

  const std::string& source() const { return source_; }
  // Where the value of these keys came from: "--set key=value" for the newest override that set one of them
  // (or a map above it), else source(). Errors about a value name it.
  std::string sourceOfAny(const std::vector<std::string>& dotted_keys) const;
  std::string sourceOf(const std::string& dotted_key) const { return sourceOfAny({dotted_key}); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string source_;
};

}  // namespace sonopath::core
