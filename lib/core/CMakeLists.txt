p2f_add_module(core
  SOURCES error.cpp types.cpp box_faces.cpp units.cpp build_info.cpp provenance.cpp timer.cpp memory.cpp progress.cpp
  DEPS Eigen3::Eigen fmt::fmt spdlog::spdlog)
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "P2F_VERSION=\"${PROJECT_VERSION}\";P2F_GIT_COMMIT=\"${P2F_GIT_COMMIT}\"")
