add_executable(bench_lbm_sc sc_arrays.cpp)
target_link_libraries(bench_lbm_sc PRIVATE p2f::lbm CLI11::CLI11)
target_include_directories(bench_lbm_sc PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/lbm)
# lbm_cases.hpp reads data/zick_homsy_1982_sc.csv from the source tree.
target_compile_definitions(bench_lbm_sc PRIVATE P2F_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
p2f_apply_common(bench_lbm_sc)
