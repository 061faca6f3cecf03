#include "io/atomic_file.hpp"

#include "core/error.hpp"
#include "io_test_support.hpp"

#include <stdexcept>

using p2f::io::AtomicFile;
using p2f::io::write_text_file_atomically;
using p2f::io::test::read_file;
using p2f::io::test::TempDir;
using p2f::io::test::write_file;

namespace {

void write_temp(const AtomicFile& f, const std::string& contents) { write_file(f.temp_path(), contents); }

}  // namespace

TEST_CASE("io: a commit replaces an existing file", "[io]") {
  TempDir dir;
  const std::string target = dir.file("out.txt");
  write_file(target, "old");
  {
    AtomicFile f(target);
    CHECK(read_file(target) == "old");  // untouched while the new contents are written
    write_temp(f, "new contents");
    f.commit();
    CHECK(f.committed());
  }
  CHECK(read_file(target) == "new contents");
  CHECK(dir.listing() == std::vector<std::string>{"out.txt"});
}

TEST_CASE("io: an exception before commit leaves the old file intact and no temporary behind", "[io]") {
  TempDir dir;
  const std::string target = dir.file("out.txt");
  write_file(target, "old");
  try {
    AtomicFile f(target);
    write_temp(f, "half writ");
    throw std::runtime_error("simulated failure");
  } catch (const std::runtime_error&) {
  }
  CHECK(read_file(target) == "old");
  CHECK(dir.listing() == std::vector<std::string>{"out.txt"});
}

TEST_CASE("io: keep_on_failure keeps the partial file under the given name", "[io]") {
  TempDir dir;
  const std::string target = dir.file("run.h5");
  write_file(target, "previous run");
  {
    AtomicFile f(target);
    f.keep_on_failure(target + ".partial");
    write_temp(f, "partial");
  }
  CHECK(read_file(target) == "previous run");
  CHECK(read_file(target + ".partial") == "partial");
  CHECK(dir.listing() == std::vector<std::string>{"run.h5", "run.h5.partial"});
}

TEST_CASE("io: the temporary lies beside the target, hidden, and missing folders are created", "[io]") {
  TempDir dir;
  const std::string target = dir.file("a/b/c/out.txt");
  AtomicFile f(target);
  const std::filesystem::path temp(f.temp_path());
  CHECK(temp.parent_path() == std::filesystem::path(target).parent_path());
  CHECK(temp.filename().string().rfind(".out.txt.tmp-", 0) == 0);
  CHECK(std::filesystem::exists(temp));  // reserved by creating it
  CHECK(f.final_path() == target);
}

TEST_CASE("io: two writers of the same target get different temporaries", "[io]") {
  TempDir dir;
  AtomicFile a(dir.file("x"));
  AtomicFile b(dir.file("x"));
  CHECK(a.temp_path() != b.temp_path());
}

TEST_CASE("io: write_text_file_atomically writes exactly the given bytes", "[io]") {
  TempDir dir;
  const std::string contents = std::string("line 1\nline 2\r\n\0binary\xff", 24);
  write_text_file_atomically(dir.file("f.bin"), contents);
  CHECK(read_file(dir.file("f.bin")) == contents);
  write_text_file_atomically(dir.file("f.bin"), "");
  CHECK(read_file(dir.file("f.bin")).empty());
  CHECK(dir.listing() == std::vector<std::string>{"f.bin"});
}

TEST_CASE("io: a folder that cannot be created is an InputError naming it and the reason", "[io]") {
  TempDir dir;
  write_file(dir.file("plain"), "a file, not a folder");
  const std::string target = dir.file("plain/sub/out.txt");
  try {
    AtomicFile f(target);
    FAIL("no exception");
  } catch (const p2f::InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find(dir.file("plain/sub")) != std::string::npos);
    CHECK(msg.find("Not a directory") != std::string::npos);
  }
}

TEST_CASE("io: a failed commit is a RunError naming the target and the reason, and cleans up", "[io]") {
  TempDir dir;
  const std::string target = dir.file("taken");
  std::filesystem::create_directories(target + "/inside");  // a non-empty folder cannot be replaced
  {
    AtomicFile f(target);
    write_temp(f, "x");
    try {
      f.commit();
      FAIL("no exception");
    } catch (const p2f::RunError& e) {
      const std::string msg = e.what();
      CHECK(msg.find(target) != std::string::npos);
      CHECK(msg.find("rename") != std::string::npos);
      CHECK(msg.find("directory") != std::string::npos);  // strerror: "Is a directory"
    }
    CHECK_FALSE(f.committed());
  }
  CHECK(dir.listing() == std::vector<std::string>{"taken"});
}

TEST_CASE("io: an empty path is an InputError", "[io]") {
  CHECK_THROWS_AS(AtomicFile(""), p2f::InputError);
}
