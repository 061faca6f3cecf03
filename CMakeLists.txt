cmake_minimum_required(VERSION 3.25)
project(pore2field VERSION 0.1.0 LANGUAGES CXX C)

# ---- options -------------------------------------------------------------
option(P2F_BUILD_TESTS "Build the Catch2 test suite" ON)
option(P2F_BUILD_BENCHMARKS "Build the benchmarks" OFF)
option(P2F_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
set(P2F_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address;undefined")
option(P2F_WERROR "Treat warnings as errors" OFF)
set(P2F_LBM "AUTO" CACHE STRING "Lattice-Boltzmann model through Palabos (AGPL-3.0, libplb-dev): AUTO (when found), ON, OFF")
option(P2F_NATIVE "Optimise for the building machine's CPU (-march=native); OFF for portable binaries" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(P2F_CCACHE ccache)
if(P2F_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${P2F_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${P2F_CCACHE})
endif()

# The whole project (tests included) with the same instruction set: the sweeps, contact
# loops and operators use the CPU's FMA and 256-bit vectors (on the 2-core EPYC reference VM
# a coupled oedometer step is ~15 % faster than with the x86-64 baseline). AVX-512 stays off:
# there the back-substitution's short loops ran 10 % slower with it than with AVX2, and GCC 12
# warns falsely on Eigen's AVX-512 reductions (-Wmaybe-uninitialized, GCC bug 105593).
# Results differ from a baseline build at round-off (a DEM trajectory then diverges, as with
# another compiler), never between runs of one build.
if(P2F_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native P2F_HAVE_MARCH_NATIVE)
  if(P2F_HAVE_MARCH_NATIVE)
    add_compile_options(-march=native)
    check_cxx_compiler_flag(-mno-avx512f P2F_HAVE_NO_AVX512F)
    if(P2F_HAVE_NO_AVX512F)
      add_compile_options(-mno-avx512f)
    endif()
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(P2FDependencies)
include(P2FModule)

# ---- version and provenance ----------------------------------------------
find_package(Git QUIET)
set(P2F_GIT_COMMIT "unknown")
if(GIT_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                  OUTPUT_VARIABLE P2F_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE _git_rc)
  if(NOT _git_rc EQUAL 0)
    set(P2F_GIT_COMMIT "unknown")
  endif()
endif()

# ---- modules (dependency order) ------------------------------------------
add_subdirectory(lib/core)
add_subdirectory(lib/linalg)
add_subdirectory(lib/geometry)
add_subdirectory(lib/particles)
add_subdirectory(lib/dem)
add_subdirectory(lib/packing)
add_subdirectory(lib/triangulation)
add_subdirectory(lib/pfv)
add_subdirectory(lib/sim)
add_subdirectory(lib/config)
add_subdirectory(lib/io)
if(NOT P2F_LBM STREQUAL "OFF")
  add_subdirectory(lib/lbm)
endif()
add_subdirectory(apps/pore2field)

if(P2F_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(P2F_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
