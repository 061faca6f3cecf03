add_executable(bench_coupled bench_coupled.cpp)
target_link_libraries(bench_coupled PRIVATE p2f::sim p2f::io CLI11::CLI11)
p2f_apply_common(bench_coupled)

# bench_pressure_solve: the per-step pressure solve alone on a real pore mesh.
add_executable(bench_pressure_solve bench_pressure_solve.cpp)
target_link_libraries(bench_pressure_solve PRIVATE p2f::pfv p2f::triangulation p2f::io OpenMP::OpenMP_CXX CLI11::CLI11)
p2f_apply_common(bench_pressure_solve)
