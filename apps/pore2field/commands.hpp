#pragma once
/// \file The subcommands of `pore2field`. Each returns the process exit code (0 success, 1 run
/// failure); bad input is thrown as p2f::InputError, which main() turns into exit code 2.

#include "logging.hpp"

#include <string>
#include <vector>

namespace p2f::app {

/// What every subcommand receives besides its own options.
struct Context {
  Verbosity verbosity;
  int argc = 0;
  const char* const* argv = nullptr;
};

struct RunOptions {
  std::string scenario;  ///< YAML file; with `restart` empty: the checkpoint's resolved configuration.
  std::string restart;   ///< Checkpoint to continue from.
};
int run_scenario(const RunOptions& o, const Context& ctx);

struct PackOptions {
  std::string config;  ///< YAML file.
  std::string output;  ///< Packing file path; default from the config's output section.
};
int pack(const PackOptions& o, const Context& ctx);

struct PermOptions {
  std::string packing;                 ///< HDF5 or `x y z r` text.
  std::string axis = "z";              ///< x, y, z or all.
  std::string viscosity = "1e-3 Pa*s"; ///< Quantity with units.
  std::string pressure_drop = "1 Pa";  ///< Quantity with units.
  std::string solver = "auto";         ///< auto, cholmod or amg.
  double tolerance = 1e-13;            ///< Relative residual of AMG-CG: 1e-13 keeps the mass
                                       ///< balance near 1e-10 at 1e5 unknowns (1e-12: 1e-8 to
                                       ///< 3e-10; 1e-14 is below what CG reaches in double).
  std::string output;                  ///< Results file (.h5) with pressures and fluxes.
  bool json = false;
  bool tensor = false;                 ///< The permeability tensor (permeameter.tensor).
  std::string model = "pfv";           ///< pfv (pore-scale finite volumes) or lbm (lattice Boltzmann).
  std::string walls = "slip";          ///< Lateral walls: slip or no-slip.
  double resolution = 8;               ///< lbm: lattice nodes per smallest sphere diameter.
  double lbm_tolerance = 1e-6;         ///< lbm: relative change of the flux per check at convergence.
  double lbm_tau = 0.8;                ///< lbm: relaxation time (K does not depend on it; 0.8 lets a dense
                                       ///< packing's pressure field settle ~5x sooner than 3; docs/lbm.md).
};
int perm(const PermOptions& o, const Context& ctx);

struct ValidateOptions {
  std::string config;
  bool print_resolved = false;
};
int validate(const ValidateOptions& o, const Context& ctx);

struct InfoOptions {
  std::string file;
};
int info(const InfoOptions& o, const Context& ctx);

/// Multi-line text for --version.
std::string version_text();

}  // namespace p2f::app
