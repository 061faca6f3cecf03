#include "config/detail/resolved_tree.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cassert>

namespace p2f::config::detail {
namespace {

/// A key of the nested form: a leaf (entry set) or a section (children).
struct TreeNode {
  std::string key;
  const ResolvedEntry* entry = nullptr;
  std::vector<TreeNode> children;
};

TreeNode& child(TreeNode& parent, std::string_view key) {
  for (TreeNode& c : parent.children) {
    if (c.key == key) return c;
  }
  parent.children.push_back(TreeNode{std::string(key), nullptr, {}});
  return parent.children.back();
}

void insert(TreeNode& root, const ResolvedEntry& entry) {
  TreeNode* node = &root;
  std::string_view rest = entry.path;
  for (;;) {
    const std::size_t dot = rest.find('.');
    node = &child(*node, rest.substr(0, dot));
    if (dot == std::string_view::npos) break;
    rest.remove_prefix(dot + 1);
  }
  assert(node->entry == nullptr && node->children.empty() && "setting recorded twice");
  node->entry = &entry;
}

void emit_value(YAML::Emitter& out, const ResolvedEntry& e) {
  if (e.is_list) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const std::string& v : e.values) {
      if (e.is_text) out << YAML::DoubleQuoted;
      out << v;
    }
    out << YAML::EndSeq;
  } else {
    if (e.is_text) out << YAML::DoubleQuoted;
    out << (e.values.empty() ? std::string() : e.values.front());
  }
  if (!e.comment.empty()) out << YAML::Comment(e.comment);
}

void emit(YAML::Emitter& out, const TreeNode& node) {
  out << YAML::BeginMap;
  for (const TreeNode& c : node.children) {
    out << YAML::Key << c.key << YAML::Value;
    if (c.entry != nullptr) {
      emit_value(out, *c.entry);
    } else {
      emit(out, c);
    }
  }
  out << YAML::EndMap;
}

}  // namespace

void ResolvedTree::add(ResolvedEntry entry) {
  assert(std::none_of(entries_.begin(), entries_.end(),
                      [&](const ResolvedEntry& e) { return e.path == entry.path; }) &&
         "setting recorded twice");
  entries_.push_back(std::move(entry));
}

std::vector<std::string> ResolvedTree::key_paths() const {
  std::vector<std::string> paths;
  paths.reserve(entries_.size());
  for (const ResolvedEntry& e : entries_) paths.push_back(e.path);
  return paths;
}

std::string ResolvedTree::yaml(std::string_view header) const {
  TreeNode root;
  for (const ResolvedEntry& e : entries_) insert(root, e);
  YAML::Emitter out;
  if (!header.empty()) out << YAML::Comment(std::string(header));
  if (root.children.empty()) {
    out << YAML::Flow << YAML::BeginMap << YAML::EndMap;
  } else {
    emit(out, root);
  }
  return std::string(out.c_str()) + "\n";
}

std::string number_text(double value) { return fmt::format("{}", value); }

}  // namespace p2f::config::detail
