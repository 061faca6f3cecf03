p2f_add_module(dem
  SOURCES broad_phase.cpp contacts.cpp contact_law.cpp dem_params.cpp engine.cpp engine_state.cpp measures.cpp walls.cpp
  DEPS p2f::particles
  PRIVATE_DEPS OpenMP::OpenMP_CXX)
