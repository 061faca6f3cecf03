# bench_linalg: cost of the SPD solvers on PFV-shaped systems (CSV + JSON metadata).
add_executable(p2f_bench_linalg bench_linalg.cpp)
set_target_properties(p2f_bench_linalg PROPERTIES OUTPUT_NAME bench_linalg)
target_link_libraries(p2f_bench_linalg PRIVATE p2f::linalg CLI11::CLI11 nlohmann_json::nlohmann_json)
p2f_apply_common(p2f_bench_linalg)

# bench_stream: the memory floor of a back-substitution (one core's read rate by buffer size).
add_executable(p2f_bench_stream bench_stream.cpp)
set_target_properties(p2f_bench_stream PROPERTIES OUTPUT_NAME bench_stream)
target_link_libraries(p2f_bench_stream PRIVATE fmt::fmt CLI11::CLI11)
p2f_apply_common(p2f_bench_stream)
