#include "sonopath/core/config_schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sonopath::core {

bool ConfigRange::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below;
}

namespace {

std::string shortest(double v) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

}  // namespace

std::string ConfigRange::text() const {
  const bool low = std::isfinite(min), high = std::isfinite(max);
  std::string t;
  if (low && high) {
    t.append(min_open ? "(" : "[").append(shortest(min)).append(", ").append(shortest(max));
    t.append(max_open ? ")" : "]");
  } else if (low) {
    t.append(min_open ? "> " : "≥ ").append(shortest(min));
  } else if (high) {
    t.append(max_open ? "< " : "≤ ").append(shortest(max));
  }
  return t;
}

std::string ConfigRange::requirement() const {
  return (std::isfinite(min) && std::isfinite(max) ? "in " : "") + text();
}

std::string configNumberText(double v) {
  std::string s = shortest(v);
  // A whole number keeps its ".0" so that the file shows it is a number of a real quantity, not a count.
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

ConfigSchema& ConfigSchema::operator+=(const ConfigSchema& other) {
  keys.insert(keys.end(), other.keys.begin(), other.keys.end());
  headings.insert(headings.end(), other.headings.begin(), other.headings.end());
  return *this;
}

const ConfigKey* ConfigSchema::find(const std::string& key) const {
  const auto it = std::find_if(keys.begin(), keys.end(), [&](const ConfigKey& k) { return k.key == key; });
  return it == keys.end() ? nullptr : &*it;
}

namespace {

std::vector<std::string> parts(const std::string& dotted) {
  std::vector<std::string> out;
  std::stringstream in(dotted);
  for (std::string p; std::getline(in, p, '.');) out.push_back(p);
  return out;
}

std::string joined(const std::vector<std::string>& p, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += (i ? "." : "") + p[i];
  return s;
}

// "text" padded to the comment column, then "# comment".
std::string commented(const std::string& text, const std::string& comment) {
  constexpr std::size_t kColumn = 40;
  if (comment.empty()) return text;
  // Column counted in characters, not bytes (descriptions and ranges hold UTF-8 symbols).
  const auto width = static_cast<std::size_t>(std::count_if(
      text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
  return text + std::string(width < kColumn ? kColumn - width : 1, ' ') + "# " + comment;
}

}  // namespace

std::string ConfigSchema::yaml(const std::string& preamble) const {
  const auto heading = [&](const std::string& map) {
    for (const auto& [key, text] : headings)
      if (key == map) return text;
    return std::string();
  };
  std::ostringstream out;
  out << preamble;
  std::vector<std::string> open;  // the maps the previous key sat in
  std::set<std::string> closed;   // maps already left: met again, their keys were not contiguous
  for (const ConfigKey& k : keys) {
    const auto p = parts(k.key);
    const std::vector<std::string> maps(p.begin(), p.end() - 1);
    std::size_t common = 0;
    while (common < open.size() && common < maps.size() && open[common] == maps[common]) ++common;
    for (std::size_t i = common; i < open.size(); ++i) closed.insert(joined(open, i + 1));
    for (std::size_t i = common; i < maps.size(); ++i) {
      const std::string map = joined(maps, i + 1);
      if (closed.count(map))
        throw std::logic_error("config schema: the keys of " + map + " are not contiguous");
      const std::string indent(2 * i, ' ');
      if (i == 0) {
        out << '\n';
        if (const auto h = heading(map); !h.empty()) out << "# " << h << '\n';
        out << map << ":\n";
      } else {
        out << commented(indent + maps[i] + ":", heading(map)) << '\n';
      }
    }
    open = maps;
    std::string comment = k.description;
    if (!k.range.empty()) comment.append(comment.empty() ? "(" : " (").append(k.range).append(")");
    out << commented(std::string(2 * maps.size(), ' ') + p.back() + ": " + k.default_yaml, comment) << '\n';
  }
  return out.str();
}

namespace config_detail {

namespace {

[[noreturn]] void outOfRange(const ConfigTree& t, const std::string& key, const std::string& value,
                             const ConfigRange& range) {
  throw ConfigError(t.sourceOf(key) + ": " + key + " is " + value + "; it must be " + range.requirement());
}

// A value of the wrong kind (ConfigTree's error names key and value): add what would do.
[[noreturn]] void notOfItsKind(const ConfigError& e, const std::string& kind, const ConfigRange& range) {
  const std::string bounds = range.text().empty() ? "" : " " + range.requirement();
  throw ConfigError(std::string(e.what()) + " (" + kind + bounds + ")");
}

}  // namespace

double number(const ConfigTree& t, const std::string& key, double fallback, const ConfigRange& range) {
  double v = fallback;
  try {
    v = t.getDouble(key, fallback);
  } catch (const ConfigError& e) {
    notOfItsKind(e, "a finite number", range);
  }
  if (!range.contains(v)) outOfRange(t, key, configNumberText(v), range);
  return v;
}

int integer(const ConfigTree& t, const std::string& key, int fallback, const ConfigRange& range) {
  int v = fallback;
  try {
    v = t.getInt(key, fallback);
  } catch (const ConfigError& e) {
    notOfItsKind(e, "a whole number", range);
  }
  if (!range.contains(v)) outOfRange(t, key, std::to_string(v), range);
  return v;
}

std::vector<double> numbers(const ConfigTree& t, const std::string& key, std::size_t count,
                            const ConfigRange& range) {
  const auto v = t.getDoubles(key).value_or(std::vector<double>{});
  if (v.size() != count)
    throw ConfigError(t.sourceOf(key) + ": " + key + " must hold " + std::to_string(count) +
                      " numbers, not " + std::to_string(v.size()));
  if (!std::all_of(v.begin(), v.end(), [&](double x) { return range.contains(x); }))
    throw ConfigError(t.sourceOf(key) + ": " + key + " is " + listText(v) + "; each number must be " +
                      range.requirement());
  return v;
}

void badChoice(const ConfigTree& t, const std::string& key, const std::string& value,
               const std::string& choices) {
  throw ConfigError(t.sourceOf(key) + ": " + key + " is '" + value + "'; it must be one of " + choices);
}

std::string listText(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + configNumberText(v[i]);
  return s + "]";
}

}  // namespace config_detail

}  // namespace sonopath::core
