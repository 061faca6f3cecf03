p2f_add_module(config
  SOURCES scenario.cpp
  DEPS p2f::core p2f::particles p2f::io
  PRIVATE_DEPS yaml-cpp)
