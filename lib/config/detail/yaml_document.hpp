#pragma once
/// \file Turning a scenario's text into a yaml-cpp node tree, with every failure an InputError
/// that names the file, line and column. Private to lib/config (yaml-cpp stays in this module).

#include "core/error.hpp"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace p2f::config::detail {

/// Largest document accepted [bytes]: a scenario is a short hand-written file, and the limit
/// bounds the parser's time and memory on hostile input.
inline constexpr std::size_t max_document_bytes = std::size_t{1} << 20;

/// One parsed YAML document.
struct YamlDocument {
  YAML::Node root;   ///< Null when the text is empty or holds only comments.
  std::string file;  ///< Name used in messages ("case.yaml", "<string>").
};

/// Parses `text` as a single YAML document. InputError when the text is larger than
/// max_document_bytes, is malformed (`case.yaml:2:9: malformed YAML: end of sequence flow not
/// found`), is nested too deeply, or holds more than one document.
YamlDocument parse_yaml(std::string_view text, const std::string& file);

/// The 1-based location of a yaml-cpp mark (which is 0-based) in `file`; file only when the
/// mark is unknown.
SourceLocation location_of(const YAML::Mark& mark, const std::string& file);

/// The whole content of the file at `path`. InputError `cannot read 'x.yaml': No such file or
/// directory` (the system's reason) or when the file is larger than max_document_bytes.
std::string read_text_file(const std::string& path);

}  // namespace p2f::config::detail
