/// \file Permeability benchmark: one packing per process (so that the peak memory is the
/// case's own), every phase timed, the floors measured beside it, one CSV row on stdout.
///
///   bench_perm <kind: mono|bi> <n> [seed (1)] [solver: auto|cholmod|amg (auto)] [packing.txt]
///              [header]
///
/// packing.txt is read when it exists (generate_s is then 0), else the packing is generated and
/// written there. A sixth argument (any value), or P2F_BENCH_HEADER set, prints the CSV header
/// before the row. Arguments are parsed by CLI11 (--help lists them); a missing or malformed one
/// is an error (exit code 2).
///
/// The packings are dense random ones made by overlap relaxation (dense_packing.hpp); the
/// bi-disperse kind has the paper's size ratio (0.50-0.63 mm and 2.80-3.15 mm, M = 0.3).

#include "dense_packing.hpp"

#include "core/timer.hpp"
#include "io/packing_file.hpp"
#include "pfv/permeability.hpp"
#include "triangulation/triangulate.hpp"

#include "bench_cli.hpp"
#include <optional>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <string>

using namespace p2f;

int main(int argc, char** argv) {
  std::string kind;
  long n = 0;
  unsigned long seed = 1;
  std::string solver_name = "auto";
  std::string packing_path;
  std::string header;
  CLI::App app{"bench_perm: permeability of one dense packing, every phase timed; one CSV row on stdout"};
  app.add_option("kind", kind, "Size distribution: mono or bi")->required()->check(CLI::IsMember({"mono", "bi"}));
  app.add_option("n", n, "Number of spheres")->required();
  app.add_option("seed", seed, "Seed of the packing")->capture_default_str();
  app.add_option("solver", solver_name, "Linear solver")->check(CLI::IsMember({"auto", "cholmod", "amg"}))->capture_default_str();
  CLI::Option* packing_opt =
      app.add_option("packing", packing_path, "Packing file (.txt): read when it exists, else generated and written there");
  CLI::Option* header_opt =
      app.add_option("header", header, "Any value: print the CSV header first (as P2F_BENCH_HEADER=1 does)");
  app.footer("Environment: P2F_BENCH_HEADER (set: print the CSV header first)");
  if (const std::optional<int> rc = p2f::bench::parse_arguments(app, argc, argv)) return *rc;
  const bool packing_given = packing_opt->count() > 0;
  const bool print_header = header_opt->count() > 0;

  particles::PsdParams psd;
  bench::DensePackingParams dp;
  dp.n = n;
  dp.seed = seed;
  // Relaxing overlaps to 1e-3 of the radius costs minutes beyond 50 000 spheres; 1e-2 (the
  // order of a DEM packing's overlaps at sigma / E ~ 1e-3) keeps generation to a few minutes.
  dp.max_overlap = n >= 50000 ? 1e-2 : 1e-3;
  if (kind == "bi") {
    psd.kind = particles::PsdKind::bidisperse;
    psd.fine_mass_ratio = 0.3;
    dp.target_porosity = 0.30;
  } else {
    psd.kind = particles::PsdKind::monodisperse;
    dp.target_porosity = 0.38;
  }
  // An existing packing file is read instead of generated again (generation takes minutes at
  // 200 000 spheres); generate_s is then 0.
  Stopwatch clock;
  bench::DensePacking dense;
  double generate_s = 0;
  if (packing_given && std::filesystem::exists(packing_path)) {
    dense.packing = io::read_packing_text(packing_path);
    dense.porosity = particles::porosity(dense.packing);
    dense.worst_overlap = -1;  // not measured for a packing read back
  } else {
    dense = bench::make_dense_packing(psd, dp);
    generate_s = clock.seconds();
    if (packing_given) io::write_packing_text(packing_path, dense.packing);
  }

  linalg::SolverParams solver;
  solver.kind = solver_name == "cholmod" ? linalg::SolverKind::cholmod
                : solver_name == "amg"   ? linalg::SolverKind::amg_cg
                                         : linalg::SolverKind::automatic;
  solver.relative_tolerance = 1e-13;
  solver.direct_max_unknowns = 50000;  // as `pore2field perm`
  pfv::PermeameterParams perm;
  perm.axes = {2};
  clock.restart();
  const pfv::PermeabilityReport r = pfv::measure_permeability(dense.packing, pfv::FlowParams{}, perm, solver);
  const double total_s = clock.seconds();
  const double bare_cgal_s = triangulation::bare_insertion_seconds(dense.packing);
  const auto& a = r.axes.front();
  const auto& e = r.estimates;  // Schlichter, Terzaghi-Peck, Kozeny-Carman, van der Hoef
  const auto& t = r.times;
  if (print_header || std::getenv("P2F_BENCH_HEADER"))
    fmt::print("kind,n,seed,porosity,worst_overlap,n_hidden,n_cells,n_pores,solver,generate_s,"
               "triangulate_s,bare_cgal_s,geometry_s,assemble_s,analyse_s,factorise_s,solve_s,"
               "fluxes_s,perm_total_s,floor_s,peak_rss_mb,K,K_star,mass_balance,iterations,"
               "K_over_KC,K_over_vdH,K_over_Schlichter,K_over_TP\n");
  const double floor_s = bare_cgal_s + t.get("analyse") + t.get("factorise") + t.get("solve");
  fmt::print("{},{},{},{:.6f},{:.3e},{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},"
             "{:.3f},{:.3f},{:.3f},{:.1f},{:.6e},{:.6g},{:.2e},{},{:.4f},{:.4f},{:.4f},{:.4f}\n",
             kind, n, seed, r.measures.porosity, dense.worst_overlap, r.n_hidden_spheres, r.n_cells,
             r.n_pores, linalg::to_string(a.flow.solver.used), generate_s, t.get("triangulate"), bare_cgal_s,
             t.get("geometry"), t.get("assemble"), t.get("analyse"), t.get("factorise"), t.get("solve"),
             t.get("fluxes"), total_s, floor_s, static_cast<double>(peak_memory_bytes()) / 1e6, a.K,
             a.K_star, a.mass_balance, a.flow.solver.iterations, a.K / e[2].K, a.K / e[3].K, a.K / e[0].K,
             a.K / e[1].K);
  return 0;
}
