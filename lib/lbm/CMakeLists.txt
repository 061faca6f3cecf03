# The lattice-Boltzmann reference model (optional: Palabos is AGPL-3.0; the rest of the
# project builds and passes its tests without it). Palabos stays inside palabos_stokes.cpp.
find_path(P2F_PALABOS_INCLUDE_DIR palabos3D.h PATH_SUFFIXES palabos)
find_library(P2F_PALABOS_LIBRARY NAMES plb)
find_path(P2F_TINYXML_INCLUDE_DIR tinyxml.h)
find_package(MPI QUIET COMPONENTS C)
if(NOT (P2F_PALABOS_INCLUDE_DIR AND P2F_PALABOS_LIBRARY AND P2F_TINYXML_INCLUDE_DIR AND MPI_C_FOUND))
  if(P2F_LBM STREQUAL "ON")
    message(FATAL_ERROR "pore2field: P2F_LBM=ON needs Palabos; install the Debian package 'libplb-dev' "
                        "(or run scripts/setup)")
  endif()
  message(STATUS "pore2field: Palabos not found (Debian package libplb-dev): building without the "
                 "lattice-Boltzmann model (perm --model lbm)")
  set(P2F_HAVE_LBM OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "pore2field: lattice-Boltzmann model with Palabos (${P2F_PALABOS_LIBRARY})")

p2f_add_module(lbm
  SOURCES voxel_grid.cpp palabos_stokes.cpp permeability.cpp
  DEPS p2f::core p2f::particles p2f::pfv
  PRIVATE_DEPS MPI::MPI_C)
target_include_directories(p2f_lbm SYSTEM PRIVATE ${P2F_PALABOS_INCLUDE_DIR} ${P2F_TINYXML_INCLUDE_DIR})
target_link_libraries(p2f_lbm PRIVATE ${P2F_PALABOS_LIBRARY})
# Debian's libplb is built for MPI: the headers must see the same configuration.
set_source_files_properties(palabos_stokes.cpp PROPERTIES
  COMPILE_DEFINITIONS "PLB_MPI_PARALLEL;PLB_USE_POSIX;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1"
  # Palabos's templates instantiated here: their warnings are not ours.
  COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter")
target_compile_definitions(p2f_lbm PUBLIC P2F_HAVE_LBM=1)
set(P2F_HAVE_LBM ON PARENT_SCOPE)
