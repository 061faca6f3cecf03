# Fuzz targets of the readers (YAML scenario, text packing, HDF5 packing, checkpoint, quantity).
#
# Each target (fuzz_<name>.cpp, defining LLVMFuzzerTestOneInput) is built two ways:
# - always, as `<target>_replay` with replay_main.cpp and any compiler, and run by CTest over its
#   corpus tests/fuzz/corpus/<name>/ (the seeds and every crash input kept as a regression), in
#   the Release and sanitizer suites alike;
# - with -DP2F_BUILD_FUZZERS=ON and clang, as a libFuzzer executable `<target>` (libFuzzer comes
#   with Debian's libclang-rt-14-dev). For coverage feedback from the libraries, not only from the
#   target's own file, the libraries must be compiled with -fsanitize=fuzzer-no-link and the
#   sanitizers: scripts/fuzz configures build-fuzz/ so and runs each target for a bounded time
#   (scripts/test does, after the suites).

if(P2F_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "P2F_BUILD_FUZZERS needs clang: configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (or run scripts/fuzz)")
  endif()
  if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    message(WARNING "P2F_BUILD_FUZZERS: the libraries are not instrumented for coverage; add "
                    "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link (scripts/fuzz does)")
  endif()
endif()

# p2f_add_fuzzer(<name> <source> <deps>...): the replay test of `name` over corpus/<name without
# fuzz_>/, and with P2F_BUILD_FUZZERS the libFuzzer executable `name` (ASan and UBSan; any UBSan
# report aborts, so the fuzzer records it as a crash).
function(p2f_add_fuzzer name source)
  string(REPLACE "fuzz_" "" _corpus ${name})
  add_executable(${name}_replay ${source} replay_main.cpp)
  target_link_libraries(${name}_replay PRIVATE p2f_sanitizer_options ${ARGN})
  target_compile_options(${name}_replay PRIVATE ${P2F_WARNINGS})
  add_test(NAME "fuzz: ${name} corpus replay"
           COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_corpus})
  if(P2F_BUILD_FUZZERS)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${ARGN})
    target_compile_options(${name} PRIVATE ${P2F_WARNINGS} -fsanitize=fuzzer,address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endfunction()

p2f_add_fuzzer(fuzz_yaml fuzz_yaml.cpp p2f::config)
p2f_add_fuzzer(fuzz_text fuzz_text.cpp p2f::io)
p2f_add_fuzzer(fuzz_quantity fuzz_quantity.cpp p2f::core)
p2f_add_fuzzer(fuzz_hdf5_packing fuzz_hdf5_packing.cpp p2f::io)
p2f_add_fuzzer(fuzz_checkpoint fuzz_checkpoint.cpp p2f::io)
