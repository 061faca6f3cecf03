#include "config/detail/yaml_document.hpp"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace p2f::config::detail {
namespace {

InputError too_large(const std::string& file) {
  return InputError(fmt::format("{}: the document is larger than {} bytes; a scenario is a short "
                                "text file",
                                file, max_document_bytes));
}

}  // namespace

SourceLocation location_of(const YAML::Mark& mark, const std::string& file) {
  if (mark.is_null() || mark.line < 0 || mark.column < 0) return SourceLocation{file, 0, 0};
  return SourceLocation{file, mark.line + 1, mark.column + 1};
}

YamlDocument parse_yaml(std::string_view text, const std::string& file) {
  if (text.size() > max_document_bytes) throw too_large(file);
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(std::string(text));
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own guard against stack exhaustion; its message ("bad file") says nothing.
    throw input_error(location_of(e.mark, file), "", "",
                      fmt::format("malformed YAML: nested more than {} levels deep", e.depth()));
  } catch (const YAML::Exception& e) {  // ParserException, and any other yaml-cpp failure
    throw input_error(location_of(e.mark, file), "", "", fmt::format("malformed YAML: {}", e.msg));
  }
  if (documents.size() > 1) {
    throw input_error(location_of(documents[1].Mark(), file), "", "",
                      "more than one YAML document (a second '---' or '...' line); a scenario is "
                      "one document");
  }
  return YamlDocument{documents.empty() ? YAML::Node() : documents.front(), file};
}

std::string read_text_file(const std::string& path) {
  const auto cannot_read = [&](int error) {
    return InputError(fmt::format("cannot read '{}': {}", path, std::strerror(error)));
  };
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"),
                                                          &std::fclose);
  if (!f) throw cannot_read(errno);
  std::string text;
  errno = 0;
  char buffer[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, f.get());
    text.append(buffer, n);
    if (text.size() > max_document_bytes) throw too_large(path);
    if (n < sizeof buffer) break;
  }
  if (std::ferror(f.get())) throw cannot_read(errno != 0 ? errno : EIO);
  return text;
}

}  // namespace p2f::config::detail
