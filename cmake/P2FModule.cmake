# p2f_add_module(<name> SOURCES ... DEPS ... [PRIVATE_DEPS ...])
# Creates the static library p2f_<name> with alias p2f::<name>. Headers are included as
# "<name>/header.hpp" from lib/.

set(P2F_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string at -O3
# (GCC bug 105329); they are not in our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND P2F_WARNINGS -Wno-restrict)
endif()

function(p2f_apply_common target)
  target_compile_options(${target} PRIVATE ${P2F_WARNINGS})
  if(P2F_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(P2F_SANITIZE)
    string(REPLACE ";" "," _san "${P2F_SANITIZE}")
    # -O1: the sanitizers' recommended level; at -O0 the Eigen-heavy DEM and PFV tests run
    # tens of times slower than the checks need.
    # GCC's -Wmaybe-uninitialized misfires on libstdc++ (std::regex, std::function) once the
    # sanitizers' instrumentation is optimised; the Release build keeps the warning.
    target_compile_options(${target} PUBLIC -fsanitize=${_san} -fno-omit-frame-pointer -O1
                           $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
    target_link_options(${target} PUBLIC -fsanitize=${_san})
  endif()
endfunction()

function(p2f_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(p2f_${name} STATIC ${M_SOURCES})
  add_library(p2f::${name} ALIAS p2f_${name})
  target_include_directories(p2f_${name} PUBLIC ${PROJECT_SOURCE_DIR}/lib)
  target_link_libraries(p2f_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  p2f_apply_common(p2f_${name})
endfunction()
