#include "config/detail/yaml_document.hpp"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <vector>

namespace p2f::config::detail {
namespace {

InputError too_large(const std::string& file) {
  return InputError(
      fmt::format("{}: the document is larger than {} bytes; a scenario is a short "
                  "text file",
                  file, max_document_bytes));
}

/// Records where each document starts and ignores every other event.
class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;

  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// Throws unless `text` holds at most one document.
///
/// Not YAML::LoadAll: in yaml-cpp 0.7 it never returns on a text starting with ',' (the parser
/// reports an empty document without consuming the token, again and again, until memory runs
/// out; found by tests/fuzz/fuzz_yaml). So the documents are walked one event pass at a time,
/// at most three of them, and a document that starts where the previous one did means the
/// parser is stuck on a token it cannot use.
void require_single_document(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  if (!parser.HandleNextDocument(starts) || !parser.HandleNextDocument(starts)) return;
  parser.HandleNextDocument(starts);  // a third one tells a stuck parser from a real document
  const std::vector<YAML::Mark>& m = starts.marks;
  for (std::size_t i = 1; i < m.size(); ++i) {
    if (m[i].pos != m[i - 1].pos) continue;
    const auto at = static_cast<std::size_t>(m[i].pos);
    throw input_error(location_of(m[i], file), "", "",
                      at < text.size() ? fmt::format("malformed YAML: unexpected '{}'", text[at])
                                       : std::string("malformed YAML"));
  }
  throw input_error(location_of(m[1], file), "", "",
                    "more than one YAML document (a second '---' or '...' line); a scenario is "
                    "one document");
}

}  // namespace

SourceLocation location_of(const YAML::Mark& mark, const std::string& file) {
  if (mark.is_null() || mark.line < 0 || mark.column < 0) return SourceLocation{file, 0, 0};
  return SourceLocation{file, mark.line + 1, mark.column + 1};
}

YamlDocument parse_yaml(std::string_view text, const std::string& file) {
  if (text.size() > max_document_bytes) throw too_large(file);
  const std::string copy(text);
  YAML::Node root;
  try {
    require_single_document(copy, file);
    root = YAML::Load(copy);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own guard against stack exhaustion; its message ("bad file") says nothing.
    throw input_error(location_of(e.mark, file), "", "",
                      fmt::format("malformed YAML: nested more than {} levels deep", e.depth()));
  } catch (const YAML::Exception& e) {  // ParserException, and any other yaml-cpp failure
    throw input_error(location_of(e.mark, file), "", "", fmt::format("malformed YAML: {}", e.msg));
  }
  return YamlDocument{root, file};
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
