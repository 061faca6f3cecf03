#include "config/detail/yaml_document.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace p2f;
using namespace p2f::config::detail;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_yaml(text, "case.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected an InputError for: " << text);
  return {};
}

/// A file in a fresh temporary folder, removed with it.
class TempFile {
 public:
  explicit TempFile(const std::string& contents) {
    dir_ = std::filesystem::temp_directory_path() /
           ("p2f_test_yaml_document_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "case.yaml").string();
    std::ofstream(path_, std::ios::binary) << contents;
  }
  ~TempFile() { std::filesystem::remove_all(dir_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }
  std::string dir() const { return dir_.string(); }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

}  // namespace

TEST_CASE("config: malformed YAML is reported at its 1-based line and column", "[config]") {
  CHECK(error_of("psd:\n  kind: [monodisperse\n") ==
        "case.yaml:3:1: malformed YAML: end of sequence flow not found");
  CHECK(error_of("a: 1\n\tb: 2\n") ==
        "case.yaml:2:1: malformed YAML: illegal tab when looking for indentation");
  CHECK(error_of("a: b: c\n") == "case.yaml:1:5: malformed YAML: illegal map value");
  CHECK(error_of("a: [1]]\n") == "case.yaml:1:7: malformed YAML: illegal flow end");
  CHECK(error_of("a: *nothing\n") ==
        "case.yaml:1:4: malformed YAML: the referenced anchor is not defined");
}

TEST_CASE("config: a deeply nested document is an error, not a crash", "[config]") {
  const std::string flow(10000, '[');
  CHECK_THROWS_WITH(parse_yaml(flow, "case.yaml"),
                    Catch::StartsWith("case.yaml:") && Catch::Contains("nested more than"));
  std::string block;
  for (int i = 0; i < 1000; ++i) block += std::string(static_cast<std::size_t>(i), ' ') + "a:\n";
  CHECK_THROWS_WITH(parse_yaml(block, "case.yaml"), Catch::Contains("nested more than"));
}

TEST_CASE("config: a second YAML document is rejected", "[config]") {
  CHECK(error_of("a: 1\n---\nb: 2\n") ==
        "case.yaml:2:1: more than one YAML document (a second '---' or '...' line); a scenario "
        "is one document");
  CHECK_NOTHROW(parse_yaml("---\na: 1\n...\n", "case.yaml"));
}

TEST_CASE("config: an empty or comment-only document has a null root", "[config]") {
  CHECK(parse_yaml("", "case.yaml").root.IsNull());
  CHECK(parse_yaml("# nothing\n\n", "case.yaml").root.IsNull());
  CHECK(parse_yaml("~\n", "case.yaml").root.IsNull());
  CHECK(parse_yaml("a: 1\n", "case.yaml").root.IsMap());
  CHECK(parse_yaml("a: 1\n", "case.yaml").file == "case.yaml");
}

TEST_CASE("config: a document larger than the limit is rejected", "[config]") {
  const std::string big = "a: \"" + std::string(max_document_bytes, 'x') + "\"\n";
  CHECK_THROWS_WITH(parse_yaml(big, "case.yaml"),
                    Catch::StartsWith("case.yaml: the document is larger than 1048576 bytes"));
}

TEST_CASE("config: yaml-cpp's 0-based marks become 1-based locations", "[config]") {
  YAML::Mark mark;
  mark.line = 11;
  mark.column = 4;
  const SourceLocation at = location_of(mark, "case.yaml");
  CHECK(at.str() == "case.yaml:12:5");
  CHECK(location_of(YAML::Mark::null_mark(), "case.yaml").str() == "case.yaml");
}

TEST_CASE("config: a text file is read whole", "[config]") {
  const TempFile file("psd:\n  kind: sieve\n\0tail");
  CHECK(read_text_file(file.path()) == "psd:\n  kind: sieve\n");
  const TempFile empty("");
  CHECK(read_text_file(empty.path()).empty());
}

TEST_CASE("config: a missing or unreadable file names the file and the reason", "[config]") {
  CHECK_THROWS_WITH(read_text_file("no_such_dir/x.yaml"),
                    "cannot read 'no_such_dir/x.yaml': No such file or directory");
  const TempFile file("a: 1\n");
  CHECK_THROWS_WITH(read_text_file(file.dir()), "cannot read '" + file.dir() + "': Is a directory");
  if (::geteuid() != 0) {  // root reads anything
    std::filesystem::permissions(file.path(), std::filesystem::perms::none);
    CHECK_THROWS_WITH(read_text_file(file.path()),
                      "cannot read '" + file.path() + "': Permission denied");
  }
}

TEST_CASE("config: a file larger than the limit is rejected", "[config]") {
  const TempFile file(std::string(max_document_bytes + 1, '#'));
  CHECK_THROWS_WITH(read_text_file(file.path()),
                    file.path() +
                        ": the document is larger than 1048576 bytes; a scenario is a "
                        "short text file");
}
