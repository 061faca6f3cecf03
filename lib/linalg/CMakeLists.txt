include(P2FLinalgDependencies)

p2f_add_module(linalg
  SOURCES spd_solver.cpp backend_info.cpp model_problems.cpp
          detail/matrix_checks.cpp detail/solver_base.cpp detail/blas.cpp
          detail/cholmod_solver.cpp detail/supernodal_sweeps.cpp detail/amg_cg_solver.cpp detail/hypre_runtime.cpp
  DEPS p2f::core
  PRIVATE_DEPS p2f_dep::cholmod p2f_dep::hypre p2f_dep::openblas OpenMP::OpenMP_CXX)
