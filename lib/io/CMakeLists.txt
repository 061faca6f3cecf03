p2f_add_module(io
  SOURCES
    atomic_file.cpp
    checkpoint_file.cpp
    csv_file.cpp
    state_file.cpp
    describe_file.cpp
    metadata.cpp
    output_params.cpp
    packing_file.cpp
    packing_text.cpp
    results_file.cpp
    lattice_file.cpp
    detail/file_format.cpp
    detail/hdf5_data.cpp
    detail/hdf5_handles.cpp
    detail/packing_arrays.cpp
    detail/xdmf.cpp
  DEPS p2f::core p2f::particles p2f::dem
  PRIVATE_DEPS hdf5::hdf5)
