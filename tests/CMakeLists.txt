# One Catch2 executable per module (a broken module does not stop the others from building),
# each test case registered with CTest by catch_discover_tests.
include(Catch)

# Source tree paths the tests read (data/, config/, docs/, tests/lsan.supp).
set(P2F_SOURCE_DIR_DEFINE "P2F_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# Object library, not static: sanitizer_options.cpp defines symbols nothing references, which
# a static archive would drop.
add_library(p2f_catch_main OBJECT catch_main.cpp sanitizer_options.cpp)
target_link_libraries(p2f_catch_main PUBLIC Catch2::Catch2)
target_compile_definitions(p2f_catch_main PRIVATE ${P2F_SOURCE_DIR_DEFINE})
p2f_apply_common(p2f_catch_main)

# p2f_add_test_suite(<name> SOURCES ... DEPS ...)
function(p2f_add_test_suite name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(p2f_test_${name} ${T_SOURCES})
  target_link_libraries(p2f_test_${name} PRIVATE p2f_catch_main ${T_DEPS})
  target_compile_definitions(p2f_test_${name} PRIVATE ${P2F_SOURCE_DIR_DEFINE})
  p2f_apply_common(p2f_test_${name})
  catch_discover_tests(p2f_test_${name} EXTRA_ARGS --order lex
                       PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB _core_tests CONFIGURE_DEPENDS unit/core/*.cpp)
if(_core_tests)
  p2f_add_test_suite(core SOURCES ${_core_tests} DEPS p2f::core)
endif()

file(GLOB _geometry_tests CONFIGURE_DEPENDS unit/geometry/*.cpp)
if(_geometry_tests)
  p2f_add_test_suite(geometry SOURCES ${_geometry_tests} DEPS p2f::geometry)
endif()

file(GLOB _linalg_tests CONFIGURE_DEPENDS unit/linalg/*.cpp)
if(_linalg_tests)
  p2f_add_test_suite(linalg SOURCES ${_linalg_tests} DEPS p2f::linalg)
endif()

file(GLOB _particles_tests CONFIGURE_DEPENDS unit/particles/*.cpp)
if(_particles_tests)
  p2f_add_test_suite(particles SOURCES ${_particles_tests} DEPS p2f::particles)
endif()

file(GLOB _triangulation_tests CONFIGURE_DEPENDS unit/triangulation/*.cpp)
if(_triangulation_tests)
  p2f_add_test_suite(triangulation SOURCES ${_triangulation_tests} DEPS p2f::triangulation)
endif()

file(GLOB _pfv_tests CONFIGURE_DEPENDS unit/pfv/*.cpp)
if(_pfv_tests)
  p2f_add_test_suite(pfv SOURCES ${_pfv_tests} DEPS p2f::pfv)
endif()

file(GLOB _config_tests CONFIGURE_DEPENDS unit/config/*.cpp)
if(_config_tests)
  p2f_add_test_suite(config SOURCES ${_config_tests} DEPS p2f::config)
endif()

file(GLOB _io_tests CONFIGURE_DEPENDS unit/io/*.cpp)
if(_io_tests)
  p2f_add_test_suite(io SOURCES ${_io_tests} DEPS p2f::io hdf5::hdf5)
endif()

# End-to-end tests of the command-line program (exit codes, messages, outputs).
add_subdirectory(cli)

if(P2F_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
