add_executable(bench_perm bench_perm.cpp dense_packing.cpp)
target_link_libraries(bench_perm PRIVATE p2f::pfv p2f::io CLI11::CLI11)
target_include_directories(bench_perm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
p2f_apply_common(bench_perm)
