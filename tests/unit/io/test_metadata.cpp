#include "io/metadata.hpp"

#include "core/error.hpp"
#include "io/packing_file.hpp"
#include "io_test_support.hpp"

using namespace p2f;
using p2f::io::test::TempDir;

namespace {

particles::Packing one_sphere() {
  particles::Packing p;
  p.box.hi = Vec3(1, 1, 1);
  p.spheres.add(Vec3(0.5, 0.5, 0.5), 0.25);
  return p;
}

}  // namespace

TEST_CASE("io: metadata strings are stored and read back byte for byte", "[io]") {
  TempDir dir;
  io::FileMetadata m;
  m.provenance.version = "0.1.0";
  m.provenance.git_commit = "";  // empty stays empty
  m.provenance.command_line = "pore2field run 'case a.yaml' --set \"x=1\" \\ $HOME `ls`";
  m.provenance.date = p2f::utc_now_iso8601();
  m.provenance.host = "h\xc3\xb4te-\xe6\x97\xa5\xe6\x9c\xac";  // UTF-8
  m.resolved_config = std::string(70000, 'y') + "\n\ttabs & <xml> \"quotes\"\r\n";
  m.kind = "ignored: the writer sets it";
  io::write_packing(dir.file("p.h5"), one_sphere(), m);
  const io::FileMetadata back = io::read_metadata(dir.file("p.h5"));
  CHECK(back.provenance.version == m.provenance.version);
  CHECK(back.provenance.git_commit.empty());
  CHECK(back.provenance.command_line == m.provenance.command_line);
  CHECK(back.provenance.date == m.provenance.date);
  CHECK(back.provenance.host == m.provenance.host);
  CHECK(back.resolved_config == m.resolved_config);
  CHECK(back.kind == "packing");
}

TEST_CASE("io: read_metadata rejects files that are not pore2field HDF5 files", "[io]") {
  TempDir dir;
  CHECK_THROWS_AS(io::read_metadata(dir.file("missing.h5")), InputError);
  io::test::write_foreign_hdf5(dir.file("f.h5"));
  CHECK_THROWS_WITH(io::read_metadata(dir.file("f.h5")), Catch::Contains("not a pore2field file"));
}
