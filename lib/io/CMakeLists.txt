p2f_add_module(io
  SOURCES atomic_file.cpp packing_file.cpp results_file.cpp output_params.cpp
  DEPS p2f::core p2f::particles
  PRIVATE_DEPS hdf5::hdf5)
