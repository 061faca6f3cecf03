#pragma once
/// \file Factories of the backends; their classes (and CHOLMOD / hypre headers) stay in the
/// .cpp files.

#include "linalg/spd_solver.hpp"

#include <memory>

namespace p2f::linalg::detail {

/// CHOLMOD supernodal LL' with METIS ordering (cholmod_solver.cpp).
std::unique_ptr<SpdSolver> make_cholmod_solver(const SolverParams& params);

/// hypre PCG + BoomerAMG on one MPI rank (amg_cg_solver.cpp).
std::unique_ptr<SpdSolver> make_amg_cg_solver(const SolverParams& params);

}  // namespace p2f::linalg::detail
