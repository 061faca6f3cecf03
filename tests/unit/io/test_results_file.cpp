#include "io/results_file.hpp"

#include "core/error.hpp"
#include "io/packing_file.hpp"
#include "io_test_support.hpp"

#include <set>

using namespace p2f;
using p2f::io::test::H5File;
using p2f::io::test::read_file;
using p2f::io::test::TempDir;
using p2f::io::test::write_file;

namespace {

particles::ParticleSet some_particles(std::size_t n, double shift) {
  particles::ParticleSet p;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = p.add(Vec3(0.1 * static_cast<double>(i) + shift, 0.5, 0.5), 0.04, 2650.0,
                                static_cast<ParticleId>(10 + i));
    p.velocity[k] = Vec3(0, 0, -static_cast<double>(i));
  }
  return p;
}

io::PoreFrame some_pores() {
  io::PoreFrame pores;
  pores.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)};
  pores.cells = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  pores.cell_fields.push_back({"pressure", "Pa", {100.0, 200.0}, {}});
  pores.cell_fields.push_back({"flux", "m^3/s", {}, {Vec3(1, 0, 0), Vec3(0, 1, 0)}});
  return pores;
}

io::FileMetadata results_metadata() {
  io::FileMetadata m;
  m.provenance = {"0.1.0", "c0ffee", "pore2field run case.yaml", "2026-12-14T18:06:57Z", "node7"};
  m.resolved_config = "output:\n  name: r\n";
  return m;
}

/// Three frames: 4 particles with a pressure field, then 4 with pores, then 6 without pores.
void write_three_frames(io::ResultsWriter& w) {
  const auto p4 = some_particles(4, 0.0);
  std::vector<io::Field> fields{{"pressure_force", "N", {}, std::vector<Vec3>(4, Vec3(1, 2, 3))},
                                {"coordination", "1", {1, 2, 3, 4}, {}}};
  w.write_frame(0.0, 0, p4, fields);
  const io::PoreFrame pores = some_pores();
  w.write_frame(0.5, 100, p4, fields, &pores);
  w.write_frame(1.25, 250, some_particles(6, 1.0));
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_CASE("io: a results file holds every frame with units, under its final name after finish", "[io]") {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  {
    io::ResultsWriter w(path, results_metadata());
    write_three_frames(w);
    CHECK(w.n_frames() == 3);
    CHECK_FALSE(std::filesystem::exists(path));  // still under its temporary name
    w.finish();
  }
  CHECK(dir.listing() == std::vector<std::string>{"r.h5", "r.xdmf"});
  H5File f(path);
  CHECK(f.string_attribute("/", "format") == "pore2field-results");
  CHECK(f.string_attribute("/metadata", "kind") == "results");
  CHECK(f.string_attribute("/metadata", "host") == "node7");
  CHECK(f.double_attribute("/frames/000001", "time") == 0.5);
  CHECK(f.double_attribute("/frames/000001", "step") == 100.0);
  CHECK(f.double_attribute("/frames/000002", "time") == 1.25);
  CHECK(f.shape("/frames/000000/particles/position") == std::vector<hsize_t>{4, 3});
  CHECK(f.shape("/frames/000000/particles/radius") == std::vector<hsize_t>{4});
  CHECK(f.shape("/frames/000000/particles/id") == std::vector<hsize_t>{4});
  CHECK(f.shape("/frames/000000/particles/velocity") == std::vector<hsize_t>{4, 3});
  CHECK(f.shape("/frames/000000/particles/pressure_force") == std::vector<hsize_t>{4, 3});
  CHECK(f.shape("/frames/000000/particles/coordination") == std::vector<hsize_t>{4});
  CHECK(f.string_attribute("/frames/000000/particles/position", "units") == "m");
  CHECK(f.string_attribute("/frames/000000/particles/velocity", "units") == "m/s");
  CHECK(f.string_attribute("/frames/000000/particles/pressure_force", "units") == "N");
  CHECK(f.string_attribute("/frames/000000/particles/id", "units") == "1");
  CHECK_FALSE(f.exists("/frames/000000/pores"));
  CHECK(f.shape("/frames/000001/pores/points") == std::vector<hsize_t>{5, 3});
  CHECK(f.shape("/frames/000001/pores/cells") == std::vector<hsize_t>{2, 4});
  CHECK(f.shape("/frames/000001/pores/pressure") == std::vector<hsize_t>{2});
  CHECK(f.shape("/frames/000001/pores/flux") == std::vector<hsize_t>{2, 3});
  CHECK(f.string_attribute("/frames/000001/pores/pressure", "units") == "Pa");
  CHECK(f.string_attribute("/frames/000001/pores/points", "units") == "m");
  CHECK(f.shape("/frames/000002/particles/position") == std::vector<hsize_t>{6, 3});
  CHECK(f.shape("/xdmf/polyvertex_4") == std::vector<hsize_t>{4});
  CHECK(f.shape("/xdmf/polyvertex_6") == std::vector<hsize_t>{6});
}

TEST_CASE("io: a results writer destroyed without finish keeps a .partial and the old file", "[io]") {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  write_file(path, "results of the previous run");
  try {
    io::ResultsWriter w(path, results_metadata());
    w.write_frame(0.0, 0, some_particles(3, 0.0));
    w.write_frame(0.1, 10, some_particles(3, 0.0));
    throw RunError("simulated failure");
  } catch (const RunError&) {
  }
  CHECK(read_file(path) == "results of the previous run");
  CHECK(dir.listing() == std::vector<std::string>{"r.h5", "r.h5.partial"});
  H5File partial(path + ".partial");  // readable: frames were flushed
  CHECK(partial.shape("/frames/000001/particles/position") == std::vector<hsize_t>{3, 3});
  CHECK(io::describe_file(path + ".partial").find("frames:     2") != std::string::npos);
}

TEST_CASE("io: the results XDMF is a temporal collection with spheres and, when present, pores", "[io]") {
  TempDir dir;
  {
    io::ResultsWriter w(dir.file("r.h5"), results_metadata());
    write_three_frames(w);
    w.finish();
  }
  const auto doc = io::test::check_xdmf(dir.path() / "r.xdmf");
  const auto temporal = doc->all("Domain").at(0)->kids("Grid");
  REQUIRE(temporal.size() == 1);
  CHECK(temporal[0]->attr("CollectionType") == "Temporal");
  const auto frames = temporal[0]->kids("Grid");
  REQUIRE(frames.size() == 3);
  const std::vector<std::string> times{"0", "0.5", "1.25"};
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(frames[k]->kids("Time").at(0)->attr("Value") == times[k]);
    const auto grids = frames[k]->kids("Grid");
    REQUIRE(grids.size() == (k == 1 ? 2u : 1u));
    CHECK(grids[0]->attr("Name") == "spheres");
    CHECK(grids[0]->kids("Topology").at(0)->attr("TopologyType") == "Polyvertex");
    std::set<std::string> names;
    for (const auto* a : grids[0]->kids("Attribute")) names.insert(a->attr("Name"));
    if (k < 2)
      CHECK(names == std::set<std::string>{"coordination", "id", "pressure_force", "radius", "velocity"});
    else
      CHECK(names == std::set<std::string>{"id", "radius", "velocity"});
  }
  const auto* pores = frames[1]->kids("Grid").at(1);
  CHECK(pores->attr("Name") == "pores");
  const auto* topology = pores->kids("Topology").at(0);
  CHECK(topology->attr("TopologyType") == "Tetrahedron");
  CHECK(topology->attr("NumberOfElements") == "2");
  CHECK(io::test::trim(topology->kids("DataItem").at(0)->text) == "r.h5:/frames/000001/pores/cells");
  std::set<std::string> cell_fields;
  for (const auto* a : pores->kids("Attribute")) {
    CHECK(a->attr("Center") == "Cell");
    cell_fields.insert(a->attr("Name"));
  }
  CHECK(cell_fields == std::set<std::string>{"flux", "pressure"});
}

TEST_CASE("io: write_xdmf_for only references datasets that exist", "[io]") {
  TempDir dir;
  {
    io::ResultsWriter w(dir.file("r.h5"), results_metadata());
    write_three_frames(w);
    w.finish();
  }
  {
    H5File f(dir.file("r.h5"), true);
    f.remove("/frames/000000/particles/coordination");
    f.remove("/frames/000001/pores/cells");
    f.remove("/xdmf/polyvertex_6");
    f.replace("/frames/000002/particles/bad_rows", {5}, std::vector<double>(5, 1.0));  // not one per particle
  }
  io::write_xdmf_for(dir.file("r.h5"), dir.file("view/r2.xdmf"));
  const auto doc = io::test::check_xdmf(dir.path() / "view" / "r2.xdmf");
  const std::string text = read_file(dir.path() / "view" / "r2.xdmf");
  CHECK(text.find("../r.h5:/frames/000000/particles/position") != std::string::npos);
  CHECK(text.find("coordination\"") != std::string::npos);  // frame 1 still has it
  CHECK(text.find("000000/particles/coordination") == std::string::npos);
  CHECK(text.find("pores") == std::string::npos);  // no cells: no pore grid
  CHECK(text.find("bad_rows") == std::string::npos);
  CHECK(text.find("polyvertex_6") == std::string::npos);
}

TEST_CASE("io: a results writer rejects malformed frames and stays usable", "[io]") {
  TempDir dir;
  io::ResultsWriter w(dir.file("r.h5"), results_metadata());
  const auto p = some_particles(3, 0.0);
  CHECK_THROWS_AS(w.write_frame(0, 0, p, {{"f", "1", {1, 2}, {}}}), RunError);
  CHECK_THROWS_AS(w.write_frame(0, 0, p, {{"radius", "m", {1, 2, 3}, {}}}), RunError);
  CHECK_THROWS_AS(w.write_frame(0, 0, p, {{"a/b", "1", {1, 2, 3}, {}}}), RunError);
  CHECK_THROWS_AS(w.write_frame(0, 0, p, {{"f", "", {1, 2, 3}, {}}}), RunError);
  CHECK_THROWS_AS(w.write_frame(0, 0, p, {{"f", "1", {1, 2, 3}, std::vector<Vec3>(3)}}), RunError);
  io::PoreFrame pores = some_pores();
  pores.cells[1][2] = 5;  // only 5 points
  CHECK_THROWS_AS(w.write_frame(0, 0, p, {}, &pores), RunError);
  CHECK(w.n_frames() == 0);
  w.write_frame(0, 0, p, {{"f", "1", {1, 2, 3}, {}}});
  CHECK(w.n_frames() == 1);
  w.finish();
  CHECK_THROWS_AS(w.write_frame(1, 1, p), RunError);
  H5File f(dir.file("r.h5"));
  CHECK(f.shape("/frames/000000/particles/f") == std::vector<hsize_t>{3});
  CHECK_FALSE(f.exists("/frames/000001"));
}

TEST_CASE("io: describe_file summarises a packing: kind, provenance, spheres and the tree", "[io]") {
  TempDir dir;
  particles::Packing p;
  p.box.hi = Vec3(1, 1, 1);
  p.spheres.add(Vec3(0.3, 0.3, 0.3), 0.1);
  p.spheres.add(Vec3(0.7, 0.7, 0.7), 0.2);
  p.target_porosity = 0.9;
  io::FileMetadata m = results_metadata();
  m.provenance.command_line = "pore2field pack case.yaml";
  io::write_packing(dir.file("p.h5"), p, m);
  const std::string text = io::describe_file(dir.file("p.h5"));
  INFO(text);
  CHECK(text.find("kind:       packing (format pore2field-packing, version 1)") != std::string::npos);
  CHECK(text.find("written by: pore2field 0.1.0 (commit c0ffee)") != std::string::npos);
  CHECK(text.find("command:    pore2field pack case.yaml") != std::string::npos);
  CHECK(text.find("spheres:    2\n") != std::string::npos);
  CHECK(text.find("box:        [0, 0, 0] .. [1, 1, 1] m") != std::string::npos);
  CHECK(text.find("(target 0.9)") != std::string::npos);
  CHECK(text.find("radius:     min 0.1 m, mean 0.15 m, max 0.2 m") != std::string::npos);
  CHECK(text.find("    position  (2, 3) float64 [m]") != std::string::npos);
  CHECK(text.find("    id  (2) int64 [1]") != std::string::npos);
}

TEST_CASE("io: describe_file summarises results: frame count, time range, first and last frame", "[io]") {
  TempDir dir;
  {
    io::ResultsWriter w(dir.file("r.h5"), results_metadata());
    for (int k = 0; k < 5; ++k) w.write_frame(0.5 * k, 10 * k, some_particles(2, 0.0));
    w.finish();
  }
  const std::string text = io::describe_file(dir.file("r.h5"));
  INFO(text);
  CHECK(text.find("kind:       results") != std::string::npos);
  CHECK(text.find("frames:     5, time 0 s .. 2 s") != std::string::npos);
  CHECK(text.find("000000/") != std::string::npos);
  CHECK(text.find("... 3 more frames ...") != std::string::npos);
  CHECK(text.find("000004/") != std::string::npos);
  CHECK(text.find("000002/") == std::string::npos);
  CHECK(text.find("velocity  (2, 3) float64 [m/s]") != std::string::npos);
}

TEST_CASE("io: describe_file rejects files that are not pore2field HDF5 files", "[io]") {
  TempDir dir;
  write_file(dir.file("t.txt"), "0 0 0 1\n");
  CHECK(input_error_of([&] { io::describe_file(dir.file("t.txt")); }) ==
        "'" + dir.file("t.txt") + "' is not an HDF5 file");
  io::test::write_foreign_hdf5(dir.file("f.h5"));
  CHECK(input_error_of([&] { io::describe_file(dir.file("f.h5")); }).find("not a pore2field file") !=
        std::string::npos);
}

TEST_CASE("io: hdf5_version reports the library linked in", "[io]") {
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  CHECK(io::hdf5_version() ==
        std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release));
}

TEST_CASE("io: no HDF5 identifier stays open after writing, reading or failing", "[io]") {
  TempDir dir;
  const auto open_ids = [] { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); };
  REQUIRE(open_ids() == 0);
  {
    io::ResultsWriter w(dir.file("r.h5"), results_metadata());
    write_three_frames(w);
    CHECK_THROWS_AS(w.write_frame(0, 0, some_particles(2, 0), {{"x", "1", {1}, {}}}), RunError);
    w.finish();
  }
  {
    io::ResultsWriter unfinished(dir.file("u.h5"), results_metadata());
    unfinished.write_frame(0, 0, some_particles(2, 0));
  }
  CHECK(open_ids() == 0);
  particles::Packing p;
  p.box.hi = Vec3(1, 1, 1);
  p.spheres.add(Vec3(0.5, 0.5, 0.5), 0.1);
  io::write_packing(dir.file("p.h5"), p, {});
  io::read_packing(dir.file("p.h5"));
  io::describe_file(dir.file("r.h5"));
  io::read_metadata(dir.file("u.h5.partial"));
  CHECK_THROWS_AS(io::read_packing(dir.file("r.h5")), InputError);  // a results file
  {
    H5File f(dir.file("p.h5"), true);
    f.remove("/spheres/id");
  }
  CHECK_THROWS_AS(io::read_packing(dir.file("p.h5")), InputError);
  CHECK(open_ids() == 0);
}

TEST_CASE("io: a frame without particles is stored and left out of the XDMF", "[io]") {
  TempDir dir;
  {
    io::ResultsWriter w(dir.file("r.h5"), results_metadata());
    w.write_frame(0.0, 0, particles::ParticleSet{});
    w.write_frame(1.0, 1, some_particles(2, 0.0));
    w.finish();
  }
  H5File f(dir.file("r.h5"));
  CHECK(f.shape("/frames/000000/particles/position") == std::vector<hsize_t>{0, 3});
  const auto doc = io::test::check_xdmf(dir.path() / "r.xdmf");
  const auto frames = doc->all("Domain").at(0)->kids("Grid").at(0)->kids("Grid");
  REQUIRE(frames.size() == 2);
  CHECK(frames[0]->kids("Grid").empty());
  CHECK(frames[1]->kids("Grid").size() == 1);
}

TEST_CASE("io: field names with XML special characters are escaped in the XDMF", "[io]") {
  TempDir dir;
  const std::string name = "a&b\"<c>'d";
  {
    io::ResultsWriter w(dir.file("r.h5"), results_metadata());
    w.write_frame(0.0, 0, some_particles(2, 0.0), {{name, "1", {1, 2}, {}}});
    w.finish();
  }
  const auto doc = io::test::check_xdmf(dir.path() / "r.xdmf");
  std::set<std::string> names;
  for (const auto* a : doc->all("Attribute")) names.insert(a->attr("Name"));
  CHECK(names.count(name) == 1);
}

TEST_CASE("io: throats are written as a Polyline grid with their fields", "[io]") {
  TempDir dir;
  io::PoreFrame pores = some_pores();
  pores.throat_points = {Vec3(0.2, 0.2, 0.2), Vec3(0.6, 0.6, 0.6)};
  pores.throat_segments = {{0, 1}};
  pores.throat_fields.push_back({"flux_z", "m^3/s", {3.5e-9}, {}});
  {
    io::ResultsWriter w(dir.file("t.h5"), results_metadata());
    w.write_frame(0.0, 0, some_particles(4, 0.0), {}, &pores);
    w.finish();
  }
  const auto doc = io::test::check_xdmf(dir.path() / "t.xdmf");
  const auto frame = doc->all("Domain").at(0)->kids("Grid").at(0)->kids("Grid").at(0);
  const auto grids = frame->kids("Grid");
  REQUIRE(grids.size() == 3);
  CHECK(grids[2]->attr("Name") == "throats");
  const auto* topology = grids[2]->kids("Topology").at(0);
  CHECK(topology->attr("TopologyType") == "Polyline");
  CHECK(topology->attr("NodesPerElement") == "2");
  CHECK(topology->attr("NumberOfElements") == "1");
  CHECK(grids[2]->kids("Attribute").at(0)->attr("Name") == "flux_z");
  // A segment pointing outside the throat points is refused before anything is written.
  pores.throat_segments = {{0, 2}};
  io::ResultsWriter bad(dir.file("bad.h5"), results_metadata());
  CHECK_THROWS_WITH(bad.write_frame(0.0, 0, some_particles(4, 0.0), {}, &pores), Catch::Contains("throat 0"));
}
