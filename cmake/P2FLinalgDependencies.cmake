# Third-party libraries of lib/linalg only (included from lib/linalg/CMakeLists.txt, so no
# other module sees them). Each failure names the Debian package to install, like
# cmake/P2FDependencies.cmake. Defines the imported targets
#   p2f_dep::cholmod   CHOLMOD (SuiteSparse), headers in <suitesparse/..> as "cholmod.h"
#   p2f_dep::hypre     hypre (ParCSR, BoomerAMG, PCG) with its MPI
#   p2f_dep::openblas  OpenBLAS, linked directly so that it provides the BLAS CHOLMOD calls
# Imported targets' include folders are SYSTEM, so their headers raise no warnings here.

include_guard(GLOBAL)  # p2f_require comes from P2FDependencies, included by the top level

# ---- CHOLMOD ----------------------------------------------------------------------------------
find_path(P2F_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(P2F_CHOLMOD_LIBRARY NAMES cholmod)
find_library(P2F_SUITESPARSECONFIG_LIBRARY NAMES suitesparseconfig)
if(P2F_CHOLMOD_INCLUDE_DIR AND P2F_CHOLMOD_LIBRARY AND P2F_SUITESPARSECONFIG_LIBRARY)
  set(P2F_CHOLMOD_FOUND TRUE)
endif()
p2f_require(P2F_CHOLMOD_FOUND libsuitesparse-dev)
if(NOT TARGET p2f_dep::cholmod)
  add_library(p2f_dep::cholmod INTERFACE IMPORTED)
  set_target_properties(p2f_dep::cholmod PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${P2F_CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${P2F_CHOLMOD_LIBRARY};${P2F_SUITESPARSECONFIG_LIBRARY}")
endif()

# ---- OpenBLAS -----------------------------------------------------------------------------------
# Debian's libblas.so.3 is an alternatives link (reference BLAS or OpenBLAS). Linking
# libopenblas directly puts it ahead of libblas.so.3 in the executable's symbol search order,
# so CHOLMOD's dgemm_/dsyrk_/dtrsm_ resolve to OpenBLAS whatever the alternative says, and
# openblas_set_num_threads() is available for SolverParams::threads.
find_library(P2F_OPENBLAS_LIBRARY NAMES openblas)
p2f_require(P2F_OPENBLAS_LIBRARY libopenblas-dev)
if(NOT TARGET p2f_dep::openblas)
  add_library(p2f_dep::openblas INTERFACE IMPORTED)
  set_target_properties(p2f_dep::openblas PROPERTIES
    INTERFACE_LINK_LIBRARIES "${P2F_OPENBLAS_LIBRARY};${CMAKE_DL_LIBS}")
endif()

# ---- hypre and MPI ----------------------------------------------------------------------------
# Debian builds hypre with MPI only (no sequential variant is packaged), so MPI is linked and
# lib/linalg initialises it lazily on one rank (see lib/linalg/detail/hypre_runtime.cpp).
find_package(MPI QUIET COMPONENTS C)
p2f_require(MPI_C_FOUND libopenmpi-dev)
find_path(P2F_HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(P2F_HYPRE_LIBRARY NAMES HYPRE)
if(P2F_HYPRE_INCLUDE_DIR AND P2F_HYPRE_LIBRARY)
  set(P2F_HYPRE_FOUND TRUE)
endif()
p2f_require(P2F_HYPRE_FOUND libhypre-dev)
if(NOT TARGET p2f_dep::hypre)
  add_library(p2f_dep::hypre INTERFACE IMPORTED)
  set_target_properties(p2f_dep::hypre PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${P2F_HYPRE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${P2F_HYPRE_LIBRARY};MPI::MPI_C"
    # HYPRE.h includes mpi.h; without these Open MPI's mpi.h also pulls in the deprecated C++
    # bindings (libmpi_cxx), which nothing here uses.
    INTERFACE_COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
endif()
