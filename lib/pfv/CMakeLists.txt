p2f_add_module(pfv
  SOURCES pore_geometry.cpp detail/throat.cpp pore_flow.cpp permeability.cpp permeability_tensor.cpp fluid_forces.cpp volume_rates.cpp
  DEPS p2f::triangulation p2f::geometry p2f::linalg
  PRIVATE_DEPS OpenMP::OpenMP_CXX)
