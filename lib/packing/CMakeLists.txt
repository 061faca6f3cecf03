p2f_add_module(packing
  SOURCES packer.cpp
  DEPS p2f::dem)
