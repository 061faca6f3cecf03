p2f_add_module(config
  SOURCES scenario.cpp particles_sections.cpp dem_sections.cpp io_sections.cpp sim_sections.cpp
          detail/map_reader.cpp detail/resolved_tree.cpp detail/yaml_document.cpp
  DEPS p2f::core p2f::particles p2f::dem p2f::packing p2f::io p2f::pfv p2f::sim
  PRIVATE_DEPS yaml-cpp)
