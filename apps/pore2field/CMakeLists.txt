add_executable(pore2field main.cpp)
target_link_libraries(pore2field PRIVATE p2f::core p2f::particles p2f::config p2f::io CLI11::CLI11)
p2f_apply_common(pore2field)
