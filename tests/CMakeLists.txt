# One Catch2 executable per module (a broken module does not stop the others from building),
# each test case registered with CTest by catch_discover_tests.
include(Catch)

# Source tree paths the tests read (data/, config/, docs/, tests/lsan.supp).
set(P2F_SOURCE_DIR_DEFINE "P2F_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# Object library, not static: sanitizer_options.cpp defines symbols nothing references, which
# a static archive would drop.
add_library(p2f_sanitizer_options OBJECT sanitizer_options.cpp)
target_compile_definitions(p2f_sanitizer_options PRIVATE ${P2F_SOURCE_DIR_DEFINE})
p2f_apply_common(p2f_sanitizer_options)
add_library(p2f_catch_main OBJECT catch_main.cpp)
target_link_libraries(p2f_catch_main PUBLIC Catch2::Catch2)
p2f_apply_common(p2f_catch_main)

# p2f_add_test_suite(<name> SOURCES ... DEPS ...)
function(p2f_add_test_suite name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(p2f_test_${name} ${T_SOURCES})
  target_link_libraries(p2f_test_${name} PRIVATE p2f_catch_main p2f_sanitizer_options ${T_DEPS})
  target_compile_definitions(p2f_test_${name} PRIVATE ${P2F_SOURCE_DIR_DEFINE})
  p2f_apply_common(p2f_test_${name})
  # Tests tagged [slow] (seconds in Release, minutes under the sanitizers) run in the Release
  # suite only; the sanitizer suite still drives the same code through the fast cases.
  set(_spec "")
  if(P2F_SANITIZE)
    set(_spec "~[slow]")
  endif()
  catch_discover_tests(p2f_test_${name} TEST_SPEC ${_spec} EXTRA_ARGS --order lex
                       PROPERTIES TIMEOUT 600)
endfunction()

# One suite per module, from tests/unit/<module>/*.cpp. The io tests also probe files with
# the HDF5 C API directly, independently of the code under test.
set(_extra_deps_io hdf5::hdf5)
set(_extra_deps_sim hdf5::hdf5 OpenMP::OpenMP_CXX)  # the restart tests share the io tests' helpers
set(_extra_deps_linalg OpenMP::OpenMP_CXX)  # solves inside a parallel region
foreach(_module IN ITEMS core geometry linalg particles dem packing triangulation pfv sim config io)
  file(GLOB _tests CONFIGURE_DEPENDS unit/${_module}/*.cpp)
  if(_tests)
    p2f_add_test_suite(${_module} SOURCES ${_tests} DEPS p2f::${_module} ${_extra_deps_${_module}})
  endif()
endforeach()

# End-to-end tests of the command-line program (exit codes, messages, outputs).
add_subdirectory(cli)

# The validation study's quick mode (benchmarks/study).
add_subdirectory(study)
add_subdirectory(layout)

# The readers' fuzz targets: their corpora replayed in every suite; libFuzzer runs with clang.
add_subdirectory(fuzz)

# The lattice-Boltzmann reference model, when this build has Palabos.
if(TARGET p2f_lbm)
  file(GLOB _lbm_tests CONFIGURE_DEPENDS unit/lbm/*.cpp)
  p2f_add_test_suite(lbm SOURCES ${_lbm_tests} DEPS p2f::lbm)
endif()
