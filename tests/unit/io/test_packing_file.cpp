#include "io/packing_file.hpp"

#include "core/error.hpp"
#include "io_test_support.hpp"

#include <fcntl.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

using namespace p2f;
using p2f::io::test::H5File;
using p2f::io::test::read_file;
using p2f::io::test::same_bits;
using p2f::io::test::TempDir;
using p2f::io::test::write_file;

namespace {

/// sign * m * 10^e with e in [e_min, e_max] (subnormals below 1e-308), or an exact subnormal
/// bit pattern, or +-0.
double extreme(std::mt19937_64& rng, int e_min, int e_max, bool positive) {
  std::uniform_int_distribution<int> kind(0, 9), exponent(e_min, e_max);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  const double sign = positive || (rng() & 1) ? 1.0 : -1.0;
  switch (kind(rng)) {
    case 0: return sign * std::bit_cast<double>((rng() & 0x000FFFFFFFFFFFFFull) | 1);  // subnormal
    case 1: return positive ? std::numeric_limits<double>::denorm_min() : -0.0;
    default: return sign * mantissa(rng) * std::pow(10.0, exponent(rng));
  }
}

/// Random bytes 1..255 (no NUL: HDF5 strings end at NUL).
std::string random_bytes(std::mt19937_64& rng, std::size_t n) {
  std::string s(n, ' ');
  for (char& c : s) c = static_cast<char>(1 + rng() % 255);
  return s;
}

particles::Packing random_packing(std::mt19937_64& rng, std::size_t n) {
  particles::Packing p;
  p.box.lo = Vec3(-1e300, std::numeric_limits<double>::denorm_min(), -1e300);
  p.box.hi = Vec3(1e300, 1e300, 1.0000000000000002e300);
  std::set<ParticleId> ids{0, std::numeric_limits<ParticleId>::max() - 1};
  std::uniform_int_distribution<ParticleId> any_id(0, std::numeric_limits<ParticleId>::max() - 1);
  while (ids.size() < n) ids.insert(any_id(rng));
  std::vector<ParticleId> order(ids.begin(), ids.end());
  std::shuffle(order.begin(), order.end(), rng);
  for (ParticleId id : order) {
    // Centres in the box (a reader refuses one outside it): y from the box's denormal floor up.
    const Vec3 c(extreme(rng, -323, 297, false),
                 std::max(std::abs(extreme(rng, -323, 297, false)), p.box.lo.y()),
                 extreme(rng, -323, 297, false));
    p.spheres.add(c, extreme(rng, -323, 9, true), 0.0, id);
  }
  p.psd.kind = "sieve";
  p.psd.diameters = {1e-4, 2.5e-4, 1e-3};
  p.psd.passing = {0.1, 0.55, 1.0};
  p.psd.fine_mass_ratio = 0.3;
  p.psd.homothety = 2.5;
  p.target_porosity = 0.37;
  return p;
}

/// A few well-separated spheres in a unit box.
particles::Packing small_packing() {
  particles::Packing p;
  p.box.hi = Vec3(1, 1, 1);
  p.spheres.add(Vec3(0.25, 0.25, 0.25), 0.1);
  p.spheres.add(Vec3(0.75, 0.75, 0.75), 0.2);
  p.spheres.add(Vec3(0.25, 0.75, 0.5), 0.05);
  p.psd.kind = "monodisperse";
  return p;
}

io::FileMetadata some_metadata() {
  io::FileMetadata m;
  m.provenance = {"0.1.0", "abc123", "pore2field pack case.yaml", "2026-12-14T18:06:57Z", "host"};
  m.resolved_config = "psd:\n  kind: monodisperse\n";
  return m;
}

void require_bit_exact(const particles::Packing& a, const particles::Packing& b) {
  REQUIRE(a.spheres.n() == b.spheres.n());
  for (int d = 0; d < 3; ++d) {
    CHECK(same_bits(a.box.lo[d], b.box.lo[d]));
    CHECK(same_bits(a.box.hi[d], b.box.hi[d]));
  }
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < a.spheres.n(); ++i) {
    for (int d = 0; d < 3; ++d)
      mismatches += same_bits(a.spheres.position[i][d], b.spheres.position[i][d]) ? 0 : 1;
    mismatches += same_bits(a.spheres.radius[i], b.spheres.radius[i]) ? 0 : 1;
  }
  CHECK(mismatches == 0);
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// Writes small_packing() to dir/name and returns the path.
std::string written(const TempDir& dir, const std::string& name = "p.h5") {
  const std::string path = dir.file(name);
  io::write_packing(path, small_packing(), some_metadata());
  return path;
}

}  // namespace

// ---- HDF5 ---------------------------------------------------------------------

TEST_CASE("io: an HDF5 packing round trip is bit-exact, including subnormals and extreme exponents", "[io]") {
  std::mt19937_64 rng(20261214);
  TempDir dir;
  const particles::Packing original = random_packing(rng, 2000);
  io::FileMetadata meta = some_metadata();
  meta.provenance.command_line = random_bytes(rng, 300);
  meta.resolved_config = random_bytes(rng, 100000);  // beyond the 64 KiB attribute limit
  io::History history{{"step", {0, 1, 2, 3}},
                      {"porosity", {0.7, 0.5, 4.9e-324, -0.0}},
                      {"friction angle [deg]", {30, 20, std::numeric_limits<double>::infinity(),
                                                std::numeric_limits<double>::quiet_NaN()}}};
  const std::string path = dir.file("random.h5");
  io::write_packing(path, original, meta, history);

  io::History back_history;
  const particles::Packing back = io::read_packing(path, &back_history);
  require_bit_exact(original, back);
  CHECK(back.spheres.id == original.spheres.id);
  CHECK(back.spheres.check_invariants());
  CHECK(back.psd.kind == "sieve");
  CHECK(back.psd.diameters == original.psd.diameters);
  CHECK(back.psd.passing == original.psd.passing);
  CHECK(back.psd.fine_mass_ratio == 0.3);
  CHECK(back.psd.homothety == 2.5);
  CHECK(back.target_porosity == 0.37);
  REQUIRE(back_history.size() == history.size());
  for (const auto& [name, column] : history) {
    REQUIRE(back_history.count(name) == 1);
    REQUIRE(back_history[name].size() == column.size());
    for (std::size_t k = 0; k < column.size(); ++k) CHECK(same_bits(back_history[name][k], column[k]));
  }
  const io::FileMetadata m = io::read_metadata(path);
  CHECK(m.provenance.command_line == meta.provenance.command_line);
  CHECK(m.resolved_config == meta.resolved_config);
  CHECK(m.kind == "packing");
}

TEST_CASE("io: a packing file has the documented layout with units", "[io]") {
  TempDir dir;
  const std::string path = dir.file("p.h5");
  io::History history{{"step", {1, 2}}, {"porosity", {0.5, 0.4}}};
  for (int c = 0; c < 10; ++c) history["column_" + std::to_string(c)] = {1.0 * c, 2.0 * c};
  io::write_packing(path, small_packing(), some_metadata(), history);
  H5File f(path);
  CHECK(f.string_attribute("/", "format") == "pore2field-packing");
  CHECK(f.double_attribute("/", "format_version") == 1.0);
  CHECK(f.shape("/box/lo") == std::vector<hsize_t>{3});
  CHECK(f.shape("/box/hi") == std::vector<hsize_t>{3});
  CHECK(f.shape("/spheres/id") == std::vector<hsize_t>{3});
  CHECK(f.shape("/spheres/position") == std::vector<hsize_t>{3, 3});
  CHECK(f.shape("/spheres/radius") == std::vector<hsize_t>{3});
  for (const char* ds : {"/box/lo", "/box/hi", "/spheres/position", "/spheres/radius", "/psd/diameters"})
    CHECK(f.string_attribute(ds, "units") == "m");
  CHECK(f.string_attribute("/spheres/id", "units") == "1");
  CHECK(f.string_attribute("/psd/passing", "units") == "1");
  CHECK(f.string_attribute("/psd", "kind") == "monodisperse");
  CHECK(f.double_attribute("/psd", "fine_mass_ratio") == -1.0);
  CHECK(f.double_attribute("/psd", "homothety") == 1.0);
  const double solid = particles::sphere_volume(0.1) + particles::sphere_volume(0.2) +
                       particles::sphere_volume(0.05);
  CHECK(f.double_attribute("/porosity", "porosity").value() == Approx(1.0 - solid).epsilon(1e-12));
  CHECK(f.double_attribute("/porosity", "target_porosity") == -1.0);
  CHECK(f.shape("/history/step") == std::vector<hsize_t>{2});
  CHECK(f.shape("/history/porosity") == std::vector<hsize_t>{2});
  for (const char* a : {"version", "git_commit", "command_line", "date", "host", "kind"})
    CHECK(f.string_attribute("/metadata", a).has_value());
  CHECK(f.string_attribute("/metadata", "git_commit") == "abc123");
  CHECK(f.shape("/metadata/resolved_config") == std::vector<hsize_t>{});
  CHECK(f.shape("/xdmf/polyvertex_3") == std::vector<hsize_t>{3});
  // Checksums on everything read back: the file's metadata (superblock 2 or later, the HDF5 1.10
  // format) and each non-empty array's data (Fletcher-32 chunks), so a damaged byte is an error.
  CHECK(f.superblock_version() >= 2);
  for (const char* ds : {"/box/lo", "/box/hi", "/spheres/id", "/spheres/position", "/spheres/radius",
                         "/history/step", "/xdmf/polyvertex_3"})
    CHECK(f.checksummed(ds));
  for (const char* g : {"/", "/metadata", "/spheres", "/history"}) CHECK(f.compact(g));
}

TEST_CASE("io: a variable-length string in a packing is refused, naming file, object and why", "[io]") {
  // pore2field wrote variable-length strings before 2026-12 (and h5py writes a Python str so): a
  // damaged one crashed HDF5 1.10 inside its global heap, so none is read now.
  TempDir dir;
  const std::string path = dir.file("p.h5");
  io::write_packing(path, small_packing(), some_metadata());
  {
    H5File f(path, true);
    f.set_string_attribute("/spheres/radius", "units", "m", /*variable_length=*/true);
  }
  const std::string error = input_error_of([&] { io::read_packing(path); });
  CHECK_THAT(error, Catch::Contains(path));
  CHECK_THAT(error, Catch::Contains("attribute 'units' of '/spheres/radius'"));
  CHECK_THAT(error, Catch::Contains("variable-length string"));
  CHECK_THAT(error, Catch::Contains("scripts/upgrade_h5.py"));
}

TEST_CASE("io: writing a packing replaces the old file atomically and writes its XDMF", "[io]") {
  TempDir dir;
  write_file(dir.file("p.h5"), "old");
  written(dir);
  CHECK(dir.listing() == std::vector<std::string>{"p.h5", "p.xdmf"});
  CHECK(io::read_packing(dir.file("p.h5")).spheres.n() == 3);
}

TEST_CASE("io: the packing XDMF is one Polyvertex grid referencing existing datasets by file name", "[io]") {
  TempDir dir;
  written(dir);
  const auto doc = io::test::check_xdmf(dir.path() / "p.xdmf");
  const auto grids = doc->all("Grid");
  REQUIRE(grids.size() == 1);
  const auto* topology = grids[0]->kids("Topology").at(0);
  CHECK(topology->attr("TopologyType") == "Polyvertex");
  CHECK(topology->attr("NumberOfElements") == "3");
  CHECK(io::test::trim(grids[0]->kids("Geometry").at(0)->kids("DataItem").at(0)->text) ==
        "p.h5:/spheres/position");
  std::set<std::string> names;
  for (const auto* a : grids[0]->kids("Attribute")) {
    CHECK(a->attr("Center") == "Node");
    names.insert(a->attr("Name"));
  }
  CHECK(names == std::set<std::string>{"id", "radius"});
  // The pair can be moved elsewhere: the reference is relative.
  TempDir other;
  std::filesystem::rename(dir.path() / "p.h5", other.path() / "p.h5");
  std::filesystem::rename(dir.path() / "p.xdmf", other.path() / "p.xdmf");
  io::test::check_xdmf(other.path() / "p.xdmf");
}

TEST_CASE("io: a packing that breaks a rule is not written", "[io]") {
  TempDir dir;
  particles::Packing p = small_packing();
  p.spheres.radius[1] = 0.0;
  CHECK(input_error_of([&] { io::write_packing(dir.file("bad.h5"), p, {}); }) ==
        dir.file("bad.h5") + ": /spheres/radius[1] = 0 (must be finite and > 0)");
  particles::Packing empty;
  empty.box.hi = Vec3(1, 1, 1);
  CHECK(input_error_of([&] { io::write_packing(dir.file("bad.h5"), empty, {}); }) ==
        dir.file("bad.h5") + ": '/spheres' (must contain at least one sphere)");
  CHECK(dir.listing().empty());
}

TEST_CASE("io: reading a missing or non-HDF5 packing names the file", "[io]") {
  TempDir dir;
  CHECK(input_error_of([&] { io::read_packing(dir.file("none.h5")); }) ==
        "'" + dir.file("none.h5") + "' (no such file)");
  write_file(dir.file("x.h5"), "0 0 0 1\n");
  CHECK(input_error_of([&] { io::read_packing(dir.file("x.h5")); }) ==
        "'" + dir.file("x.h5") + "' is not an HDF5 file");
  CHECK(input_error_of([&] { io::read_packing(dir.path().string()); }) ==
        "'" + dir.path().string() + "' (not a regular file)");
}

TEST_CASE("io: an HDF5 file that is not a pore2field packing is rejected naming the rule", "[io]") {
  TempDir dir;
  io::test::write_foreign_hdf5(dir.file("foreign.h5"));
  CHECK(input_error_of([&] { io::read_packing(dir.file("foreign.h5")); }) ==
        dir.file("foreign.h5") + ": '/' (no 'format' attribute at the root: not a pore2field file)");
  const std::string path = written(dir);
  {
    H5File f(path, true);
    f.set_string_attribute("/", "format", "pore2field-results");
  }
  CHECK(input_error_of([&] { io::read_packing(path); }) ==
        path + ": /@format = pore2field-results (must be \"pore2field-packing\")");
}

TEST_CASE("io: reading checks datasets, shapes and values, naming file, dataset and rule", "[io]") {
  TempDir dir;
  const std::string path = written(dir);
  auto corrupt_and_read = [&](const std::function<void(H5File&)>& corrupt) {
    io::write_packing(path, small_packing(), some_metadata());
    {
      H5File f(path, true);
      corrupt(f);
    }
    return input_error_of([&] { io::read_packing(path); });
  };
  const std::string p = path + ": ";
  CHECK(corrupt_and_read([](H5File& f) { f.remove("/spheres/radius"); }) ==
        p + "'/spheres/radius' (missing dataset)");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/spheres/radius", {2}, {0.1, 0.1}); }) ==
        p + "/spheres/radius = shape (2) (must have shape (3), one per sphere of /spheres/position)");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/spheres/position", {3, 2}, std::vector<double>(6, 0.5)); }) ==
        p + "/spheres/position = shape (3, 2) (must have shape (N, 3))");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/spheres/id", {3}, {0, 1, 2}); }) ==
        p + "/spheres/id = floating-point data (must be an integer dataset)");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/spheres/radius", std::vector<double>{0.1, -0.001, 0.1}); }) ==
        p + "/spheres/radius[1] = -0.001 (must be finite and > 0)");
  CHECK(corrupt_and_read([](H5File& f) {
          f.overwrite("/spheres/position", std::vector<double>{0, 0, 0, 0, std::nan(""), 0, 0, 0, 0});
        }) == p + "/spheres/position[1][1] = nan (must be finite)");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/box/hi", std::vector<double>{1, 0, 1}); }) ==
        p + "/box/hi[1] = 0 (must be > /box/lo[1] = 0)");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/spheres/id", std::vector<std::int64_t>{4, 7, 4}); }) ==
        p + "/spheres/id[2] = 4 (must be unique; also /spheres/id[0])");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/spheres/id", std::vector<std::int64_t>{0, -1, 2}); }) ==
        p + "/spheres/id[1] = -1 (must be in [0, 9223372036854775806])");
  CHECK(corrupt_and_read([](H5File& f) { f.remove("/box"); }) == p + "'/box/lo' (missing dataset)");
  // A shape that declares more than the file stores is refused before anything is allocated.
  CHECK(corrupt_and_read([](H5File& f) {
          f.declare_unwritten("/spheres/position", {4000000000, 3});
          f.declare_unwritten("/spheres/radius", {4000000000});
          f.declare_unwritten("/spheres/id", {4000000000}, /*integer=*/true);
        }) ==
        p + "dataset '/spheres/position' declares 12000000000 elements (96000000000 bytes) but the file stores 0 "
            "bytes of it (a damaged file)");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/psd/passing", {2}, {0.5, 1}); }) ==
        p + "/psd/passing = shape (2) (must have shape (0) like /psd/diameters)");
}

TEST_CASE("io: an HDF5 file cut short is an InputError, and HDF5 prints nothing", "[io]") {
  TempDir dir;
  const std::string path = written(dir);
  const std::string bytes = read_file(path);
  write_file(path, bytes.substr(0, bytes.size() / 2));
  // Capture stderr (fd 2) while reading: HDF5's automatic error printing must be off.
  const std::string captured = dir.file("stderr.txt");
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int sink = ::open(captured.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(sink, 2);
  std::string message;
  try {
    io::read_packing(path);
  } catch (const InputError& e) {
    message = e.what();
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(sink);
  CHECK(message.rfind(path + ": ", 0) == 0);
  CHECK(read_file(captured).empty());
}

// ---- text -----------------------------------------------------------------------

TEST_CASE("io: text packings read spheres, skip comments, blank lines and extra columns", "[io]") {
  const std::string text =
      "# generated by hand\n"
      "\n"
      "0 0 0 0.5   17 extra columns\n"
      "   \t\n"
      "1.5\t2 -3e-1 0.25 # trailing comment\r\n"
      "+4 5 6 1e-3\n"
      "  # indented comment\n"
      "7 8 9 2";  // no final newline
  const particles::Packing p = io::parse_packing_text(text, "s.txt");
  REQUIRE(p.spheres.n() == 4);
  CHECK(p.spheres.position[1] == Vec3(1.5, 2, -0.3));
  CHECK(p.spheres.radius[1] == 0.25);
  CHECK(p.spheres.position[2] == Vec3(4, 5, 6));
  CHECK(p.spheres.radius[3] == 2);
  CHECK(p.spheres.id == std::vector<ParticleId>{0, 1, 2, 3});
  CHECK(p.psd.kind == "imported");
  // bounding box: min over c - r, max over c + r
  CHECK(p.box.lo == Vec3(-0.5, -0.5, -0.55));
  CHECK(p.box.hi == Vec3(9, 10, 11));
}

TEST_CASE("io: a '# box' line gives the box", "[io]") {
  const particles::Packing p =
      io::parse_packing_text("#box -1 -2 -3 1 2 3\n0 0 0 5\n", "s.txt");
  CHECK(p.box.lo == Vec3(-1, -2, -3));
  CHECK(p.box.hi == Vec3(1, 2, 3));
  const particles::Packing q = io::parse_packing_text("# boxes are below\n0 0 0 1\n", "s.txt");
  CHECK(q.box.lo == Vec3(-1, -1, -1));  // '# boxes' is a comment, not a box line
}

TEST_CASE("io: text errors give file:line:col at the offending token", "[io]") {
  auto error = [](const std::string& text) {
    return input_error_of([&] { io::parse_packing_text(text, "spheres.txt"); });
  };
  const std::string six_lines = "# c\n0 0 0 1\n0 0 0 1\n0 0 0 1\n0 0 0 1\n0 0 0 1\n";
  CHECK(error(six_lines + "0.5 0.25 0.12 -0.001\n") == "spheres.txt:7:15: r = -0.001 (must be > 0)");
  CHECK(error("1 2 0 0\n") == "spheres.txt:1:7: r = 0 (must be > 0)");
  CHECK(error("1 2 3\n") == "spheres.txt:1:6: '1 2 3' (a sphere line needs 4 columns x y z r, found 3)");
  CHECK(error("  1 2 3 # 4\n") == "spheres.txt:1:8: '1 2 3' (a sphere line needs 4 columns x y z r, found 3)");
  CHECK(error("1 abc 3 4\n") == "spheres.txt:1:3: y = abc (must be a number)");
  CHECK(error("1 2 3 4x\n") == "spheres.txt:1:7: r = 4x (must be a number)");
  CHECK(error("1,2,3,4\n") == "spheres.txt:1:8: '1,2,3,4' (a sphere line needs 4 columns x y z r, found 1)");
  CHECK(error("nan 2 3 4\n") == "spheres.txt:1:1: x = nan (must be finite)");
  CHECK(error("1 2 inf 4\n") == "spheres.txt:1:5: z = inf (must be finite)");
  CHECK(error("1 2 3 -infinity\n") == "spheres.txt:1:7: r = -infinity (must be finite)");
  CHECK(error("1 1e999 3 4\n") == "spheres.txt:1:3: y = 1e999 (out of the range of a double)");
  CHECK(error("1 2 3 0x10\n") == "spheres.txt:1:7: r = 0x10 (must be a number)");
  CHECK(error("+ 2 3 4\n") == "spheres.txt:1:1: x = + (must be a number)");
}

TEST_CASE("io: a text packing without spheres is an error", "[io]") {
  CHECK(input_error_of([] { io::parse_packing_text("", "e.txt"); }).rfind("e.txt: contains no sphere", 0) == 0);
  CHECK(input_error_of([] { io::parse_packing_text("# box 0 0 0 1 1 1\n\n# x y z r\n", "e.txt"); })
            .rfind("e.txt: contains no sphere", 0) == 0);
}

TEST_CASE("io: a malformed box line is an error at the offending token", "[io]") {
  auto error = [](const std::string& text) {
    return input_error_of([&] { io::parse_packing_text(text + "\n0.5 0.5 0.5 0.1\n", "b.txt"); });
  };
  CHECK(error("# box 0 0 0 1 1") ==
        "b.txt:1:16: box = 0 0 0 1 1 (a box line needs exactly 6 numbers xmin ymin zmin xmax ymax zmax, found 5)");
  CHECK(error("# box 0 0 0 1 1 1 1") ==
        "b.txt:1:19: box = 0 0 0 1 1 1 1 (a box line needs exactly 6 numbers xmin ymin zmin xmax ymax zmax, found more)");
  CHECK(error("# box") ==
        "b.txt:1:6: box = \"\" (a box line needs exactly 6 numbers xmin ymin zmin xmax ymax zmax, found 0)");
  CHECK(error("# box 0 0 0 1 one 1") == "b.txt:1:15: box.ymax = one (must be a number)");
  CHECK(error("# box 0 0 2 1 1 1") == "b.txt:1:17: box.zmax = 1 (must be > box.zmin = 2)");
  CHECK(error("# box 0 0 0 1 0 1") == "b.txt:1:15: box.ymax = 0 (must be > box.ymin = 0)");
  CHECK(error("# box -1e308 0 0 1e308 1 1") ==
        "b.txt:1:18: box.xmax = 1e308 (box.xmax - box.xmin must be finite)");
  CHECK(error("# box 0 0 0 1 1 1\n# box 0 0 0 2 2 2") ==
        "b.txt:2:3: box = 0 0 0 2 2 2 (given twice; first on line 1)");
  CHECK(error("# box 0 0 nan 1 1 1") == "b.txt:1:11: box.zmin = nan (must be finite)");
}

TEST_CASE("io: a degenerate bounding box asks for a box line", "[io]") {
  const std::string msg =
      input_error_of([] { io::parse_packing_text("1e300 0 0 1\n-1e300 0 0 1e308\n", "d.txt"); });
  CHECK(msg.find("d.txt: the bounding box of the spheres is degenerate or not finite") == 0);
  CHECK(input_error_of([] { io::parse_packing_text("1e20 0 0 1\n", "d.txt"); })
            .find("degenerate") != std::string::npos);
}

TEST_CASE("io: a text packing round trip is exact", "[io]") {
  std::mt19937_64 rng(7);
  TempDir dir;
  const particles::Packing original = random_packing(rng, 500);
  io::write_packing_text(dir.file("p.txt"), original);
  const std::string text = read_file(dir.file("p.txt"));
  CHECK(text.find("# box ") != std::string::npos);
  const particles::Packing back = io::read_packing_text(dir.file("p.txt"));
  require_bit_exact(original, back);
  CHECK(back.psd.kind == "imported");
  CHECK(dir.listing() == std::vector<std::string>{"p.txt"});
}

TEST_CASE("io: reading an unreadable text file names it", "[io]") {
  TempDir dir;
  CHECK(input_error_of([&] { io::read_packing_text(dir.file("no.txt")); })
            .rfind("'" + dir.file("no.txt") + "' (cannot read: No such file", 0) == 0);
  CHECK(input_error_of([&] { io::read_packing_text(dir.path().string()); }) ==
        "'" + dir.path().string() + "' (is a folder)");
}

TEST_CASE("io: read_packing_any chooses the format by content, not by extension", "[io]") {
  TempDir dir;
  io::write_packing(dir.file("really_hdf5.txt"), small_packing(), some_metadata());
  write_file(dir.file("really_text.h5"), "# box 0 0 0 1 1 1\n0.5 0.5 0.5 0.25\n");
  const particles::Packing a = io::read_packing_any(dir.file("really_hdf5.txt"));
  CHECK(a.spheres.n() == 3);
  CHECK(a.psd.kind == "monodisperse");
  const particles::Packing b = io::read_packing_any(dir.file("really_text.h5"));
  CHECK(b.spheres.n() == 1);
  CHECK(b.psd.kind == "imported");
  write_file(dir.file("short"), "\x89HD");
  CHECK(input_error_of([&] { io::read_packing_any(dir.file("short")); }).find(dir.file("short") + ":1:") == 0);
  CHECK(input_error_of([&] { io::read_packing_any(dir.file("none")); }) ==
        "'" + dir.file("none") + "' (no such file)");
}

TEST_CASE("io: an HDF5 packing must not be named .xdmf", "[io]") {
  TempDir dir;
  CHECK(input_error_of([&] { io::write_packing(dir.file("p.xdmf"), small_packing(), {}); })
            .find("must not be named *.xdmf") != std::string::npos);
}
