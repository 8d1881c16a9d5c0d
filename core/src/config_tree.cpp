#include "sonopath/core/config_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace sonopath::core {

struct ConfigTree::Impl {
  YAML::Node root = YAML::Node(YAML::NodeType::Map);
  std::vector<std::pair<std::string, std::string>> overrides;  // dotted key, the assignment as given
};

namespace {

std::vector<std::string> splitKey(const std::string& dotted) {
  std::vector<std::string> parts;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (part.empty()) throw ConfigError("config key '" + dotted + "' has an empty component");
    parts.push_back(part);
  }
  if (parts.empty()) throw ConfigError("empty config key");
  return parts;
}

// Read-only walk; returns an undefined node when a component is missing or the value is null. yaml-cpp's
// operator= assigns through a node handle, so the walk rebinds with reset().
YAML::Node lookup(const YAML::Node& root, const std::string& dotted, bool null_is_unset = true) {
  YAML::Node node;
  node.reset(root);
  for (const auto& part : splitKey(dotted)) {
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = node[part];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(child);
  }
  // `key: ~` names a key and leaves it unset (default.yaml lists optional keys so).
  return null_is_unset && node.IsNull() ? YAML::Node(YAML::NodeType::Undefined) : node;
}

// A document the dotted lookups can read whole: every key a name (a scalar, not empty, no '.': a key
// "a.b" or [a, b] could never be looked up, so it would be silently ignored), and at most kMaxNodes nodes,
// counting each use of an alias anew (every walk of the tree is then bounded, billion laughs included).
constexpr std::size_t kMaxNodes = 100000;

void checkDocument(const YAML::Node& node, const std::string& source, const std::string& prefix,
                   std::size_t& nodes) {
  if (++nodes > kMaxNodes)
    throw ConfigError(source + ": more than " + std::to_string(kMaxNodes) +
                      " values (aliases counted each time)");
  if (node.IsSequence())
    for (const auto& item : node) checkDocument(item, source, prefix, nodes);
  if (!node.IsMap()) return;
  const std::string where = prefix.empty() ? "at the top level" : "under '" + prefix + "'";
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw ConfigError(source + ": a key " + where + " is a " +
                        (kv.first.IsMap()        ? "mapping"
                         : kv.first.IsSequence() ? "list"
                                                 : "null") +
                        "; keys must be names");
    const std::string key = prefix + kv.first.Scalar();
    if (kv.first.Scalar().empty() || kv.first.Scalar().find('.') != std::string::npos)
      throw ConfigError(source + ": key '" + key + "' " +
                        (kv.first.Scalar().empty() ? "is empty" : "has a '.'; nest it as sections"));
    checkDocument(kv.second, source, key + ".", nodes);
  }
}

YAML::Node checkedRoot(YAML::Node root, const std::string& source) {
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source + ": top level must be a mapping");
  std::size_t nodes = 0;
  checkDocument(root, source, "", nodes);
  return root;
}

}  // namespace

ConfigTree::ConfigTree() : impl_(std::make_unique<Impl>()), source_("<defaults>") {}
ConfigTree::~ConfigTree() = default;
ConfigTree::ConfigTree(const ConfigTree& other)
    : impl_(std::make_unique<Impl>(Impl{YAML::Clone(other.impl_->root), other.impl_->overrides})),
      source_(other.source_) {}
ConfigTree& ConfigTree::operator=(const ConfigTree& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(Impl{YAML::Clone(other.impl_->root), other.impl_->overrides});
    source_ = other.source_;
  }
  return *this;
}
ConfigTree::ConfigTree(ConfigTree&&) noexcept = default;
ConfigTree& ConfigTree::operator=(ConfigTree&&) noexcept = default;

ConfigTree ConfigTree::fromString(const std::string& yaml, const std::string& source_name) {
  ConfigTree tree;
  tree.source_ = source_name;
  try {
    tree.impl_->root = checkedRoot(YAML::Load(yaml), source_name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": invalid YAML: " + e.what());
  }
  return tree;
}

ConfigTree ConfigTree::fromFile(const std::string& path) {
  ConfigTree tree;
  tree.source_ = path;
  // yaml-cpp opens a directory and fails only when it reads it (and leaks on that path).
  if (std::error_code ec; std::filesystem::is_directory(path, ec))
    throw ConfigError(path + ": cannot open config file (it is a directory)");
  try {
    tree.impl_->root = checkedRoot(YAML::LoadFile(path), path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open config file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": invalid YAML: " + e.what());
  }
  return tree;
}

void ConfigTree::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": not of the form key=value");
  const auto parts = splitKey(assignment.substr(0, eq));
  const std::string text = assignment.substr(eq + 1);
  // An empty value would read as null, and null as "not given": the default, silently.
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw ConfigError("--set " + assignment +
                      ": no value after '=' (a default is restored by leaving the --set out)");
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("override '" + assignment + "': value is not valid YAML: " + e.what());
  }
  std::string key = parts.front();
  for (std::size_t i = 1; i < parts.size(); ++i) key += "." + parts[i];
  std::size_t nodes = 0;
  checkDocument(value, "--set " + assignment, key + ".", nodes);
  YAML::Node node;
  node.reset(impl_->root);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!node[parts[i]] || !node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node child = node[parts[i]];
    node.reset(child);
  }
  node[parts.back()] = value;
  impl_->overrides.emplace_back(key, assignment);
}

std::string ConfigTree::sourceOfAny(const std::vector<std::string>& keys) const {
  const auto within = [](const std::string& key, const std::string& above) {
    return key == above || (key.size() > above.size() && key.compare(0, above.size(), above) == 0 &&
                            key[above.size()] == '.');
  };
  // An override's key may lie at, below or (a new section's key) above the key asked for.
  for (auto o = impl_->overrides.rbegin(); o != impl_->overrides.rend(); ++o)
    for (const auto& key : keys)
      if (within(key, o->first) || within(o->first, key)) return "--set " + o->second;
  return source_;
}

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

void dottedKeys(const YAML::Node& map, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& kv : map) {
    const std::string key = prefix + kv.first.as<std::string>();
    out.push_back(key);
    if (kv.second.IsMap()) dottedKeys(kv.second, key + ".", out);
  }
}

}  // namespace

void ConfigTree::checkKeysAgainst(const ConfigTree& schema) const {
  std::vector<std::string> mine, known;
  dottedKeys(impl_->root, "", mine);
  dottedKeys(schema.impl_->root, "", known);
  for (const auto& key : mine) {
    const YAML::Node expected = lookup(schema.impl_->root, key, false);
    if (expected.IsDefined()) {
      const YAML::Node given = lookup(impl_->root, key, false);
      if (!expected.IsMap() && given.IsMap())
        throw ConfigError(sourceOf(key) + ": '" + key + "' takes a value, not a section");
      // An empty section (`key:` with nothing under it) is null and harmless; a value in its place is not.
      if (expected.IsMap() && !given.IsMap() && !given.IsNull())
        throw ConfigError(sourceOf(key) + ": '" + key + "' is a section (" + key + ".*), not a value");
      continue;
    }
    const auto nearest = std::min_element(known.begin(), known.end(), [&](const auto& a, const auto& b) {
      return editDistance(key, a) < editDistance(key, b);
    });
    throw ConfigError(sourceOf(key) + ": unknown key '" + key + "'" +
                      (nearest == known.end() ? "" : " (did you mean '" + *nearest + "'?)"));
  }
}

namespace {

void collectLeaves(const YAML::Node& map, const std::string& prefix,
                   std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& kv : map) {
    const std::string key = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      collectLeaves(kv.second, key + ".", out);
      continue;
    }
    YAML::Emitter text;
    text << YAML::Flow << kv.second;
    out.emplace_back(key, text.c_str());
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ConfigTree::leaves() const {
  std::vector<std::pair<std::string, std::string>> out;
  collectLeaves(impl_->root, "", out);
  return out;
}

bool ConfigTree::has(const std::string& dotted_key) const {
  return lookup(impl_->root, dotted_key).IsDefined();
}

namespace {
template <typename T>
T scalarAs(const YAML::Node& node, const std::string& source, const std::string& key, const char* kind) {
  if (!node.IsScalar()) throw ConfigError(source + ": key '" + key + "' must be a " + kind);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(source + ": key '" + key + "' must be a " + kind + ", got '" + node.Scalar() + "'");
  }
}
}  // namespace

double ConfigTree::getDouble(const std::string& key, double fallback) const {
  const auto node = lookup(impl_->root, key);
  if (!node.IsDefined()) return fallback;
  const double v = scalarAs<double>(node, sourceOf(key), key, "number");
  if (!std::isfinite(v)) throw ConfigError(sourceOf(key) + ": key '" + key + "' must be finite");
  return v;
}

int ConfigTree::getInt(const std::string& key, int fallback) const {
  const auto node = lookup(impl_->root, key);
  return node.IsDefined() ? scalarAs<int>(node, sourceOf(key), key, "whole number") : fallback;
}

bool ConfigTree::getBool(const std::string& key, bool fallback) const {
  const auto node = lookup(impl_->root, key);
  return node.IsDefined() ? scalarAs<bool>(node, sourceOf(key), key, "boolean (true or false)") : fallback;
}

std::string ConfigTree::getString(const std::string& key, const std::string& fallback) const {
  const auto node = lookup(impl_->root, key);
  return node.IsDefined() ? scalarAs<std::string>(node, sourceOf(key), key, "string") : fallback;
}

std::optional<std::vector<double>> ConfigTree::getDoubles(const std::string& key) const {
  const auto node = lookup(impl_->root, key);
  if (!node.IsDefined()) return std::nullopt;
  if (!node.IsSequence()) throw ConfigError(sourceOf(key) + ": key '" + key + "' must be a list of numbers");
  std::vector<double> out;
  for (const auto& item : node) {
    const double v = scalarAs<double>(item, sourceOf(key), key, "list of numbers");
    if (!std::isfinite(v)) throw ConfigError(sourceOf(key) + ": key '" + key + "' has a non-finite entry");
    out.push_back(v);
  }
  return out;
}

}  // namespace sonopath::core
