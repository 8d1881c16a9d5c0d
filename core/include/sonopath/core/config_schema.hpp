#pragma once
// The config's schema: each key bound to the member of its section's struct that it fills, with its type,
// range and a one-line description. A key's default is that member's value in a default-constructed struct,
// so defaults live in one place (the struct's initializers); the section's reader, the shipped default.yaml
// and `sonopath config --dump` all follow from the schema. Set-up code only.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::core {

// The numbers a key may take, each bound closed or open; never NaN.
struct ConfigRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;

  static ConfigRange any() { return {}; }
  static ConfigRange positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static ConfigRange nonNegative() { return atLeast(0.0); }
  static ConfigRange atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static ConfigRange closed(double lo, double hi) { return {lo, hi}; }
  static ConfigRange open(double lo, double hi) { return {lo, hi, true, true}; }

  bool contains(double v) const;
  std::string text() const;  // "> 0", "≥ 0", "[2, 10000]", "(0, 1)"; empty when any finite number will do
  std::string requirement() const;  // what an error says a value must be: "> 0", "in [2, 10000]"
};

// What the schema says about one key; its default as YAML text ("~": unset).
struct ConfigKey {
  std::string key, type, default_yaml, range, description;
};

// The keys of one or more sections in their order, with the one-line headings of their maps.
struct ConfigSchema {
  std::vector<ConfigKey> keys;
  std::vector<std::pair<std::string, std::string>> headings;  // a map's dotted key, its heading

  ConfigSchema& operator+=(const ConfigSchema& other);
  const ConfigKey* find(const std::string& key) const;
  // The schema as a config file: every key at its default, its description and range as a comment;
  // `preamble` (comment lines) first. Throws std::logic_error if a map's keys are not contiguous.
  std::string yaml(const std::string& preamble) const;
};

// The shortest text that reads back as the same double.
std::string configNumberText(double v);

namespace config_detail {
// The readers behind ConfigSection: each throws ConfigError naming the key's source, the key, the value
// and what it must be; `fallback` is returned for a key that is absent or `~`.
double number(const ConfigTree& t, const std::string& key, double fallback, const ConfigRange& range);
int integer(const ConfigTree& t, const std::string& key, int fallback, const ConfigRange& range);
std::vector<double> numbers(const ConfigTree& t, const std::string& key, std::size_t count,
                            const ConfigRange& range);
[[noreturn]] void badChoice(const ConfigTree& t, const std::string& key, const std::string& value,
                            const std::string& choices);
std::string listText(const std::vector<double>& v);
}  // namespace config_detail

template <class S>
class ConfigSection {
 public:
  template <class T>
  using Ref = std::function<T&(S&)>;  // a member pointer or a lambda reaching a nested member

  ConfigSection& heading(const std::string& map_key, const std::string& text) {
    headings_.emplace_back(map_key, text);
    return *this;
  }

  ConfigSection& number(const std::string& key, Ref<double> ref, ConfigRange range, const std::string& what) {
    return add(
        {key, "number", "", range.requirement(), what},
        [=](const ConfigTree& t, S& s) { ref(s) = config_detail::number(t, key, ref(s), range); },
        [=](S& s) { return configNumberText(ref(s)); });
  }

  ConfigSection& integer(const std::string& key, Ref<int> ref, ConfigRange range, const std::string& what) {
    return add(
        {key, "whole number", "", range.requirement(), what},
        [=](const ConfigTree& t, S& s) { ref(s) = config_detail::integer(t, key, ref(s), range); },
        [=](S& s) { return std::to_string(ref(s)); });
  }

  ConfigSection& flag(const std::string& key, Ref<bool> ref, const std::string& what) {
    return add(
        {key, "true|false", "", "", what},
        [=](const ConfigTree& t, S& s) { ref(s) = t.getBool(key, ref(s)); },
        [=](S& s) { return std::string(ref(s) ? "true" : "false"); });
  }

  ConfigSection& text(const std::string& key, Ref<std::string> ref, const std::string& what) {
    return add(
        {key, "text", "", "", what}, [=](const ConfigTree& t, S& s) { ref(s) = t.getString(key, ref(s)); },
        [=](S& s) { return ref(s); });
  }

  // A name from `names`. `unset_by_default`: the shipped default is `~`, whose meaning `what` gives (the
  // struct's value stands for it until a reader that knows better, such as `simulate`, picks one).
  template <class E>
  ConfigSection& choice(const std::string& key, Ref<E> ref, std::vector<std::pair<std::string, E>> names,
                        const std::string& what, bool unset_by_default = false) {
    std::string choices;
    for (const auto& n : names) choices += (choices.empty() ? "" : "|") + n.first;
    return add(
        {key, choices, "", "", what},
        [=](const ConfigTree& t, S& s) {
          if (!t.has(key)) return;
          const std::string v = t.getString(key, "");
          for (const auto& n : names)
            if (n.first == v) return void(ref(s) = n.second);
          config_detail::badChoice(t, key, v, choices);
        },
        [=](S& s) {
          if (unset_by_default) return std::string("~");
          for (const auto& n : names)
            if (n.second == ref(s)) return n.first;
          return std::string("~");
        });
  }

  ConfigSection& vector3(const std::string& key, Ref<Eigen::Vector3d> ref, ConfigRange range,
                         const std::string& what) {
    return add(
        {key, "[x, y, z]", "", range.requirement(), what},
        [=](const ConfigTree& t, S& s) {
          if (!t.has(key)) return;
          const auto v = config_detail::numbers(t, key, 3, range);
          ref(s) = Eigen::Vector3d(v[0], v[1], v[2]);
        },
        [=](S& s) {
          return config_detail::listText({ref(s).x(), ref(s).y(), ref(s).z()});
        });
  }

  ConfigSection& optionalVector3(const std::string& key, Ref<std::optional<Eigen::Vector3d>> ref,
                                 const std::string& what) {
    return add(
        {key, "[x, y, z] or ~", "", "", what},
        [=](const ConfigTree& t, S& s) {
          if (!t.has(key)) return;
          const auto v = config_detail::numbers(t, key, 3, ConfigRange::any());
          ref(s) = Eigen::Vector3d(v[0], v[1], v[2]);
        },
        [=](S& s) {
          const auto& v = ref(s);
          return v ? config_detail::listText({v->x(), v->y(), v->z()}) : std::string("~");
        });
  }

  // [translational, rotational] → the diagonal of a 6-vector.
  ConfigSection& pair(const std::string& key, Ref<Vector6d> ref, ConfigRange range, const std::string& what) {
    return add(
        {key, "[translational, rotational]", "", range.requirement(), what},
        [=](const ConfigTree& t, S& s) {
          if (!t.has(key)) return;
          const auto v = config_detail::numbers(t, key, 2, range);
          ref(s) << v[0], v[0], v[0], v[1], v[1], v[1];
        },
        [=](S& s) {
          return config_detail::listText({ref(s)(0), ref(s)(3)});
        });
  }

  // A default-constructed S with every key of the section that `tree` sets read into it.
  S read(const ConfigTree& tree) const {
    S s{};
    for (const auto& f : fields_) f.read(tree, s);
    return s;
  }

  ConfigSchema schema() const {
    ConfigSchema out;
    S defaults{};
    for (const auto& f : fields_) {
      out.keys.push_back(f.key);
      out.keys.back().default_yaml = f.show(defaults);
    }
    out.headings = headings_;
    return out;
  }

 private:
  struct Field {
    ConfigKey key;
    std::function<void(const ConfigTree&, S&)> read;
    std::function<std::string(S&)> show;
  };

  ConfigSection& add(ConfigKey key, std::function<void(const ConfigTree&, S&)> read,
                     std::function<std::string(S&)> show) {
    fields_.push_back({std::move(key), std::move(read), std::move(show)});
    return *this;
  }

  std::vector<Field> fields_;
  std::vector<std::pair<std::string, std::string>> headings_;
};

}  // namespace sonopath::core
