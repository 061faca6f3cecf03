#include "io/lattice_file.hpp"

#include "io/atomic_file.hpp"
#include "io/detail/hdf5_data.hpp"
#include "io/detail/hdf5_handles.hpp"
#include "io/detail/xdmf.hpp"

#include <fmt/format.h>

namespace p2f::io {

void write_lattice_fields(const std::string& path, const LatticeFields& f) {
  const std::string xdmf_path = detail::companion_xdmf_path(path);
  const auto nodes = static_cast<hsize_t>(f.n[0] * f.n[1] * f.n[2]);
  // HDF5 and XDMF order dimensions slowest first: (z, y, x).
  const detail::Shape grid{static_cast<hsize_t>(f.n[2]), static_cast<hsize_t>(f.n[1]), static_cast<hsize_t>(f.n[0])};
  {
    AtomicFile out(path);
    {
      detail::Handle file = detail::create_file(out.temp_path());
      detail::set_string_attribute(file.get(), "format", "pore2field-lattice");
      detail::write_doubles(file.get(), "origin", f.origin.data(), {3}, "m");
      detail::write_doubles(file.get(), "spacing", &f.h, {1}, "m");
      detail::write_int64s(file.get(), "nodes", f.n.data(), {3}, "1");
      if (!f.configuration.empty()) detail::write_string_dataset(file.get(), "configuration", f.configuration);
      if (!f.lattice_options.empty())
        detail::write_string_dataset(file.get(), "lattice_options", f.lattice_options);
      if (f.solid.size() == nodes) detail::write_int64s(file.get(), "solid", f.solid.data(), grid, "1");
      for (const auto& field : f.fields) {
        detail::Shape shape = grid;
        if (field.components > 1) shape.push_back(static_cast<hsize_t>(field.components));
        detail::write_doubles(file.get(), field.name, field.values.data(), shape, field.units);
      }
      file.close();
    }
    out.commit();
  }
  const std::string ref = detail::relative_reference(path, xdmf_path);
  const std::string dims = fmt::format("{} {} {}", f.n[2], f.n[1], f.n[0]);
  const std::string points = fmt::format("{} {} {}", f.n[2] + 1, f.n[1] + 1, f.n[0] + 1);
  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"lattice\" GridType=\"Uniform\">\n";
  x += fmt::format("   <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{}\"/>\n", points);
  x += "   <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
  x += fmt::format("    <DataItem Dimensions=\"3\" Format=\"XML\">{:.17g} {:.17g} {:.17g}</DataItem>\n", f.origin[2],
                   f.origin[1], f.origin[0]);
  x += fmt::format("    <DataItem Dimensions=\"3\" Format=\"XML\">{0:.17g} {0:.17g} {0:.17g}</DataItem>\n", f.h);
  x += "   </Geometry>\n";
  auto attribute = [&](const std::string& name, const std::string& type, const std::string& number, int comps) {
    const std::string d = comps > 1 ? fmt::format("{} {}", dims, comps) : dims;
    x += fmt::format("   <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Cell\">\n", name, type);
    x += fmt::format("    <DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"8\" Format=\"HDF\">{}:/{}</DataItem>\n",
                     d, number, ref, name);
    x += "   </Attribute>\n";
  };
  if (f.solid.size() == nodes) attribute("solid", "Scalar", "Int", 1);
  for (const auto& field : f.fields)
    attribute(field.name, field.components > 1 ? "Vector" : "Scalar", "Float", field.components);
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_file_atomically(xdmf_path, x);
}

}  // namespace p2f::io
