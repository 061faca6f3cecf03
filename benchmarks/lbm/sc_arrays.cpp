/// Simple cubic arrays by the lattice-Boltzmann model against Zick & Homsy (1982): K / a^2 at
/// each solid fraction and lattice size, the sphere centre at several sub-node offsets (the
/// staircase of a single sphere depends on where it falls; their mean converges smoothly).
///   bench_lbm_sc [--sizes 16,24,32,48] [--offsets 4] [--tau 3] > sc.csv
/// Options are parsed by CLI11 (--help lists them); an unknown or malformed one is an error
/// (exit code 2).
#include "lbm_cases.hpp"

#include "bench_cli.hpp"

#include <optional>
#include <cstdio>
#include <string>
#include <vector>

using namespace p2f;
using namespace p2f::lbm;

int main(int argc, char** argv) {
  std::vector<long> sizes{16, 24, 32, 48};
  int offsets = 4;
  double tau = 3.0;
  CLI::App app{"bench_lbm_sc: simple cubic arrays by the lattice-Boltzmann model against Zick & Homsy (1982);\n"
               "one CSV row per solid fraction, lattice size and offset on stdout"};
  app.add_option("--sizes", sizes, "Lattice sizes (nodes along the unit cell's edge), comma-separated")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->capture_default_str();
  app.add_option("--offsets", offsets, "Sub-node offsets of the sphere centre along the diagonal")->capture_default_str();
  app.add_option("--tau", tau, "Relaxation time")->capture_default_str();
  if (const std::optional<int> rc = p2f::bench::parse_arguments(app, argc, argv)) return *rc;
  start_parallel_runtime();
  if (world_rank() == 0)
    std::printf("c,n,offset,R,porosity_exact,porosity_lattice,K_over_a2,zick_homsy,ratio,iterations,seconds,ranks\n");
  for (const auto& zh : test::zick_homsy_sc())
    for (long n : sizes)
      for (int o = 0; o < offsets; ++o) {
        // Offsets along the diagonal: 0, 1/(2 offsets), ... of a node spacing.
        const double shift = offsets > 1 ? 0.5 * o / offsets / static_cast<double>(n) : 0.0;
        auto cell = test::sc_cell(zh.c);
        cell.spheres.position[0] += Vec3::Constant(shift);
        const double d = 2 * cell.spheres.radius[0];
        VoxelGrid g = make_grid(cell, d * static_cast<double>(n), 1L << 31);
        voxelise(cell, {true, true, true}, g);
        StokesParams p;
        p.faces = {Face::periodic, Face::periodic, Face::periodic};
        p.tau = tau;
        p.tolerance = 1e-9;
        const StokesResult r = solve_stokes(g, p);
        const double a = cell.spheres.radius[0];
        const double K = r.K * g.h * g.h / (a * a);
        if (world_rank() == 0)
          std::printf("%g,%ld,%g,%g,%.6f,%.6f,%.8g,%.8g,%.6f,%lld,%.3f,%d\n", zh.c, n, shift * n, d * n, 1 - zh.c,
                      g.porosity(), K, zh.K_over_a2(), K / zh.K_over_a2(), static_cast<long long>(r.iterations),
                      r.seconds, r.ranks);
        std::fflush(stdout);
      }
  return 0;
}
