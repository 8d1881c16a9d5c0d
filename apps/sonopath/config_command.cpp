#include "config_command.hpp"

#include <algorithm>
#include <iostream>
#include <memory>

#include "sonopath/control/robot_model.hpp"
#include "sonopath/system/system_config.hpp"

namespace sonopath::apps {

namespace {

// key: value, its comment aligned after it.
void printAligned(const std::vector<std::pair<std::string, std::string>>& lines) {
  std::size_t width = 0;
  for (const auto& [text, comment] : lines) width = std::max(width, text.size());
  for (const auto& [text, comment] : lines)
    std::cout << text << std::string(width - text.size() + 2, ' ') << "# " << comment << '\n';
}

// Every key of the schema with its effective value and where that came from: the file, a --set, or the
// schema's default for a key the file leaves out.
void dump(const core::ConfigTree& tree) {
  const auto leaves = tree.leaves();
  std::vector<std::pair<std::string, std::string>> lines;
  for (const auto& k : system::systemConfigSchema().keys) {
    const auto leaf =
        std::find_if(leaves.begin(), leaves.end(), [&](const auto& l) { return l.first == k.key; });
    const bool given = leaf != leaves.end();
    lines.emplace_back(k.key + ": " + (given ? leaf->second : k.default_yaml),
                       given ? tree.sourceOf(k.key) : "default");
  }
  printAligned(lines);
}

void schema() {
  std::vector<std::pair<std::string, std::string>> lines;
  for (const auto& k : system::systemConfigSchema().keys) {
    std::string comment = k.type;
    if (!k.range.empty()) comment += ", " + k.range;
    if (!k.description.empty()) comment += ": " + k.description;
    lines.emplace_back(k.key + ": " + k.default_yaml, comment);
  }
  printAligned(lines);
}

}  // namespace

Command configCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("config", "The system config: the effective one (--dump) or its schema (--schema)");
  app->footer(
      "Prints to standard output; writes no file. --dump checks every value as the commands would and "
      "builds the robot model.");
  auto o = std::make_shared<ConfigOptions>();
  auto what = std::make_shared<std::string>();
  auto* dump_flag = app->add_flag_callback(
      "--dump", [what] { *what = "dump"; },
      "every key's effective value, with the file, --set or default it came from");
  auto* schema_flag = app->add_flag_callback(
      "--schema", [what] { *what = "schema"; }, "every key: its default, type, range and description");
  dump_flag->excludes(schema_flag);
  o->addTo(*app);
  return {app, [=] {
            if (what->empty()) throw UsageError("config takes --dump or --schema");
            if (*what == "schema") {
              if (!o->file.empty() || !o->sets.empty())
                throw UsageError("--schema takes no --config or --set");
              schema();
              return 0;
            }
            const auto tree = o->load();
            (void)control::RobotModel::fromRobotConfig(system::SystemConfig::fromConfig(tree).robot,
                                                       dataDir());
            dump(tree);
            return 0;
          }};
}

}  // namespace sonopath::apps
