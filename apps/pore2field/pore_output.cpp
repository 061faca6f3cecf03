#include "pore_output.hpp"
#include "perm_report.hpp"

#include "core/provenance.hpp"
#include "io/results_file.hpp"
#include "sim/pore_frame.hpp"

namespace p2f::app {

io::PoreFrame pore_frame(const particles::Packing& packing, const pfv::PermeabilityReport& r) {
  using namespace triangulation;
  io::PoreFrame f = sim::pore_mesh_frame(r.mesh, r.mesh_spheres.n() > 0 ? r.mesh_spheres : packing.spheres);
  for (const auto& a : r.axes)
    f.cell_fields.push_back({std::string("pressure_") + axis_name[a.axis], "Pa", a.flow.cell_pressure, {}});
  f.cell_fields.push_back({"void_volume", "m^3", r.geometry.void_volume, {}});
  std::vector<double> walls(r.mesh.n_cells()), isolated(r.mesh.n_cells(), 0.0);
  for (std::size_t k = 0; k < r.mesh.n_cells(); ++k) {
    walls[k] = r.mesh.n_wall_vertices(static_cast<CellIndex>(k));
    for (const auto& a : r.axes) isolated[k] = std::max(isolated[k], static_cast<double>(a.flow.isolated[k]));
  }
  f.cell_fields.push_back({"n_wall_vertices", "1", walls, {}});
  f.cell_fields.push_back({"isolated", "1", isolated, {}});

  // Throats: segments between the power centres of their two cells.
  f.throat_points = r.geometry.power_centre;
  const auto& th = r.geometry.throats;
  std::vector<double> g(th.size()), area(th.size()), rh(th.size());
  const Vec3 edge = r.mesh.box.size();
  for (std::size_t t = 0; t < th.size(); ++t) {
    std::int64_t b = th[t].cell_b;
    if (r.mesh.periodic) {  // a throat across a face ends at cell_b's translate
      const int slot = r.mesh.neighbour_slot(th[t].cell_a, th[t].cell_b);
      const auto& s = r.mesh.neighbour_shift[static_cast<std::size_t>(th[t].cell_a)][static_cast<std::size_t>(slot)];
      if (s[0] != 0 || s[1] != 0 || s[2] != 0) {
        b = static_cast<std::int64_t>(f.throat_points.size());
        f.throat_points.push_back(r.geometry.power_centre[static_cast<std::size_t>(th[t].cell_b)] +
                                  Vec3(s[0], s[1], s[2]).cwiseProduct(edge));
      }
    }
    f.throat_segments.push_back({th[t].cell_a, b});
    g[t] = th[t].conductance;
    area[t] = th[t].fluid_area;
    rh[t] = th[t].hydraulic_radius;
  }
  f.throat_fields.push_back({"conductance", "m^3/(Pa*s)", g, {}});
  f.throat_fields.push_back({"fluid_area", "m^2", area, {}});
  f.throat_fields.push_back({"hydraulic_radius", "m", rh, {}});
  for (const auto& a : r.axes)
    f.throat_fields.push_back({std::string("flux_") + axis_name[a.axis], "m^3/s", a.flow.throat_flux, {}});
  return f;
}

void write_permeability_output(const std::string& path, const particles::Packing& packing,
                               const pfv::PermeabilityReport& r, const std::string& options_yaml,
                               const Context& ctx) {
  io::FileMetadata meta;
  meta.provenance = Provenance::current(ctx.argc, ctx.argv);
  meta.resolved_config = options_yaml;
  io::ResultsWriter w(path, meta);
  const io::PoreFrame frame = pore_frame(packing, r);
  w.write_frame(0.0, 0, r.mesh_spheres.n() > 0 ? r.mesh_spheres : packing.spheres, {}, &frame);
  w.finish();
}

}  // namespace p2f::app
