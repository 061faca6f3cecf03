p2f_add_module(sim
  SOURCES checkpoint_state.cpp coupled_flow.cpp oedometer.cpp pore_frame.cpp stages.cpp terzaghi.cpp
  DEPS p2f::packing p2f::dem p2f::pfv p2f::io
  PRIVATE_DEPS OpenMP::OpenMP_CXX)
