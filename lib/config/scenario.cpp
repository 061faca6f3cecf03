#include "config/scenario.hpp"

#include "config/detail/map_reader.hpp"
#include "config/detail/sections.hpp"
#include "config/detail/yaml_document.hpp"

#include <fmt/format.h>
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

/// Every node of `node`'s tree, set by `origin`.
void mark_origin(const YAML::Node& node, const std::string& origin, detail::ReadContext& context) {
  context.origins.emplace_back(node, origin);
  if (node.IsSequence())
    for (const YAML::Node& item : node) mark_origin(item, origin, context);
  if (node.IsMap())
    for (auto it = node.begin(); it != node.end(); ++it) {
      context.origins.emplace_back(it->first, origin);
      mark_origin(it->second, origin, context);
    }
}

/// Sets `o.key` in `root` (a mapping, made one when empty) to `o.value`.
void apply(YAML::Node& root, const Override& o, detail::ReadContext& context) {
  if (root.IsNull() || !root.IsDefined()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node value;
  if (o.text) {
    value = YAML::Node(o.value);
  } else {
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      throw input_error({o.origin}, o.key, o.value, fmt::format("malformed value: {}", e.msg));
    }
  }
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = o.key.find('.', start);
    parts.push_back(o.key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node map = root;  // a handle: reset() moves it, `=` would assign through it
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!map.IsMap()) throw input_error({o.origin}, o.key, o.value, "the scenario has no mapping there");
    YAML::Node next = map[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      map[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(map[parts[i]]);
    }
    map.reset(next);
  }
  if (!map.IsMap()) throw input_error({o.origin}, o.key, o.value, "the scenario has no mapping there");
  map[parts.back()] = value;
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.Scalar() == parts.back()) {
      context.origins.emplace_back(it->first, o.origin);
      mark_origin(it->second, o.origin, context);
    }
}

Scenario read_scenario(detail::YamlDocument document, const std::vector<Override>& overrides) {
  detail::ReadContext context{document.file, {}, {}};
  for (const Override& o : overrides) apply(document.root, o, context);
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

Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides) {
  return parse_scenario(detail::read_text_file(path), path, overrides);
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& name, const std::vector<Override>& overrides) {
  return read_scenario(detail::parse_yaml(yaml_text, name), overrides);
}

std::vector<std::string> resolved_key_paths(const Scenario& scenario) {
  const detail::YamlDocument document = detail::parse_yaml(scenario.resolved_yaml, "<resolved>");
  std::vector<std::string> paths;
  if (document.root.IsMap()) collect_paths(document.root, "", 0, paths);
  return paths;
}

}  // namespace p2f::config
