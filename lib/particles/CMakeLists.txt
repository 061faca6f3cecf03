p2f_add_module(particles
  SOURCES particle_set.cpp packing.cpp psd.cpp loose_cloud.cpp params_validate.cpp
  DEPS p2f::geometry)
