#include "commands.hpp"

#include "core/build_info.hpp"
#include "io/results_file.hpp"

#ifdef P2F_HAVE_LBM
#include "lbm/stokes_solver.hpp"
#endif

#include <CLI/Version.hpp>
#include <fmt/format.h>

namespace p2f::app {

std::string version_text() {
  std::string deps;
  for (const auto& [name, v] : core_dependency_versions()) deps += fmt::format("{} {}, ", name, v);
  deps += fmt::format("HDF5 {}, yaml-cpp {}, CLI11 {}", io::hdf5_version(), P2F_YAML_CPP_VERSION,
                      CLI11_VERSION);
#ifdef P2F_HAVE_LBM
  deps += fmt::format(", {} (AGPL-3.0; perm --model lbm)", lbm::palabos_summary());
#else
  deps += ", no lattice-Boltzmann model (built without Palabos)";
#endif
  return fmt::format("pore2field {} (commit {})\ncompiler: {}\ndependencies: {}", version(),
                     git_commit(), compiler(), deps);
}

}  // namespace p2f::app
