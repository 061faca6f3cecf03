add_executable(bench_coupled bench_coupled.cpp)
target_link_libraries(bench_coupled PRIVATE p2f::sim p2f::io)
p2f_apply_common(bench_coupled)
