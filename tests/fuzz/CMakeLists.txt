# libFuzzer targets (configured with -DP2F_BUILD_FUZZERS=ON; scripts/fuzz builds and runs them).
#
# Needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (libFuzzer comes with
# Debian's libclang-rt-14-dev). For coverage feedback from the libraries, not only from the
# target's own file, the libraries must be compiled with -fsanitize=fuzzer-no-link, and with the
# sanitizers: scripts/fuzz passes -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link and
# -DP2F_SANITIZE=address;undefined.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "P2F_BUILD_FUZZERS needs clang: configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (or run scripts/fuzz)")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "P2F_BUILD_FUZZERS: the libraries are not instrumented for coverage; add "
                  "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link (scripts/fuzz does)")
endif()

# p2f_add_fuzzer(<name> <source> <deps>...): a libFuzzer executable `name` built from `source`
# (which defines LLVMFuzzerTestOneInput), linked to `deps`, with ASan and UBSan; any UBSan
# report aborts, so the fuzzer records it as a crash.
function(p2f_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${P2F_WARNINGS} -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

p2f_add_fuzzer(fuzz_yaml fuzz_yaml.cpp p2f::config)
p2f_add_fuzzer(fuzz_text fuzz_text.cpp p2f::io)
