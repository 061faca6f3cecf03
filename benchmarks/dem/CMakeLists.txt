add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE p2f::packing p2f::io CLI11::CLI11)
p2f_apply_common(bench_dem)
