p2f_add_module(geometry
  SOURCES measures.cpp sphere_box.cpp
  DEPS p2f::core)
