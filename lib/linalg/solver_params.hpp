#pragma once
/// \file Options of the pressure solvers (YAML section `linear_solver`): plain data, so that the
/// configuration depends on them and not on the solvers (spd_solver.hpp).

#include <cstdint>
#include <string_view>

namespace p2f::linalg {

/// Which backend solves the system.
enum class SolverKind {
  automatic,  ///< `cholmod` up to SolverParams::direct_max_unknowns unknowns, `amg_cg` above.
  cholmod,    ///< Direct: CHOLMOD supernodal Cholesky LL', METIS ordering.
  amg_cg,     ///< Iterative: hypre PCG preconditioned by one BoomerAMG V-cycle.
};

/// Name of a solver kind as written in YAML ("automatic", "cholmod", "amg_cg").
std::string_view to_string(SolverKind kind);

/// Parses a YAML name of a solver kind; throws InputError naming the valid names.
SolverKind solver_kind_from_string(std::string_view name);

/// Largest system [unknowns] that `automatic` gives to CHOLMOD. Measured on the PFV-shaped
/// systems of benchmarks/linalg (random geometric graph, ~7 neighbours, 3 decades of
/// conductance) on a 2-core machine: up to 2e5 unknowns the first analysis + factorisation
/// costs <= ~4 s and ~200 MB, and a factorisation beats AMG-CG from ~3 solves; beyond, its
/// memory and time grow superlinearly. The table and reasoning are in spd_solver.cpp.
inline constexpr std::int64_t default_direct_max_unknowns = 200000;

/// Options of the linear solver (YAML section `linear_solver`).
struct SolverParams {
  /// Backend; `automatic` chooses by system size (see `direct_max_unknowns`).
  SolverKind kind = SolverKind::automatic;
  /// Required relative residual ||b - A x||_2 / ||b||_2 [-], in (0, 1). The CG stopping
  /// criterion for `amg_cg`; for `cholmod` the target of iterative refinement (up to
  /// `max_refinement_steps` steps) when the plain triangular solves miss it: a direct solve
  /// that refinement cannot bring below the target is still accepted up to 1e-8 (it is as
  /// accurate as the matrix allows), and fails above.
  double relative_tolerance = 1e-10;
  /// Most conjugate-gradient iterations per solve for `amg_cg` [-], >= 1.
  int max_iterations = 1000;
  /// Most iterative-refinement steps per solve for `cholmod` [-], >= 0.
  int max_refinement_steps = 2;
  /// BLAS threads for the direct backend [-], >= 0; 0 keeps the process's setting
  /// (OPENBLAS_NUM_THREADS, or all cores). Applied process-wide through
  /// openblas_set_num_threads when a CHOLMOD solver factorises or solves. The AMG backend always runs on
  /// one core (Debian's hypre is built without OpenMP), so it ignores this.
  int threads = 0;
  /// Largest number of unknowns `automatic` solves with CHOLMOD [-], >= 0.
  std::int64_t direct_max_unknowns = default_direct_max_unknowns;

  /// Throws InputError (without location) naming the first rule broken, e.g.
  /// `linear_solver.relative_tolerance = 0 (must be in (0, 1))`.
  void validate() const;
};

}  // namespace p2f::linalg
