add_executable(pore2field main.cpp logging.cpp version.cpp cmd_run.cpp cmd_pack.cpp cmd_perm.cpp
               cmd_validate_info.cpp
               pore_output.cpp)
target_link_libraries(pore2field PRIVATE p2f::core p2f::particles p2f::packing p2f::config p2f::io p2f::pfv p2f::sim CLI11::CLI11
                      nlohmann_json::nlohmann_json
                      spdlog::spdlog)
target_compile_definitions(pore2field PRIVATE P2F_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
p2f_apply_common(pore2field)
if(TARGET p2f_lbm)
  target_sources(pore2field PRIVATE cmd_perm_lbm.cpp)
  target_link_libraries(pore2field PRIVATE p2f::lbm)
endif()
