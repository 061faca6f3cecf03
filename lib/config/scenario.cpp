#include "config/scenario.hpp"

#include "config/detail/map_reader.hpp"
#include "config/detail/sections.hpp"
#include "config/detail/yaml_document.hpp"

#include <yaml-cpp/yaml.h>

namespace p2f::config {
namespace {

constexpr const char* resolved_header =
    "pore2field scenario with every setting resolved, in SI units (docs/config.md)";

template <class Params>
void read_into(detail::MapReader& parent, std::string_view key, Params& params) {
  detail::MapReader section = parent.section(key);
  detail::read_section(section, params);
}

Scenario read_scenario(const detail::YamlDocument& document) {
  detail::ReadContext context{document.file, {}};
  Scenario s;
  detail::MapReader root(document.root, "", context);
  read_into(root, "psd", s.psd);
  read_into(root, "cloud", s.cloud);
  read_into(root, "material", s.material);
  read_into(root, "dem", s.dem);
  read_into(root, "pack", s.pack);
  read_into(root, "flow", s.flow);
  read_into(root, "permeameter", s.permeameter);
  read_into(root, "coupling", s.coupling);
  read_into(root, "linear_solver", s.linear_solver);
  {
    detail::MapReader stages = root.section("stages");
    detail::read_stages(stages, s.stages);
  }
  read_into(root, "output", s.output);
  root.finish();
  s.source = document.file;
  s.resolved_yaml = context.resolved.yaml(resolved_header);
  return s;
}

void collect_paths(const YAML::Node& map, const std::string& prefix, int depth,
                   std::vector<std::string>& paths) {
  constexpr int max_depth = 16;  // resolved_yaml is ours: a few levels at most
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string path =
        prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
    if (it->second.IsMap() && depth < max_depth) {
      collect_paths(it->second, path, depth + 1, paths);
    } else {
      paths.push_back(path);
    }
  }
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  return parse_scenario(detail::read_text_file(path), path);
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& name) {
  return read_scenario(detail::parse_yaml(yaml_text, name));
}

std::vector<std::string> resolved_key_paths(const Scenario& scenario) {
  const detail::YamlDocument document = detail::parse_yaml(scenario.resolved_yaml, "<resolved>");
  std::vector<std::string> paths;
  if (document.root.IsMap()) collect_paths(document.root, "", 0, paths);
  return paths;
}

}  // namespace p2f::config
