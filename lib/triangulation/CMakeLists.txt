find_package(CGAL QUIET)
p2f_require(CGAL_FOUND libcgal-dev)
p2f_add_module(triangulation
  SOURCES pore_mesh.cpp triangulate.cpp
  DEPS p2f::particles
  PRIVATE_DEPS CGAL::CGAL)
# CGAL's headers are heavy: keep optimisation on even in Debug so debug tests stay fast.
set_source_files_properties(triangulate.cpp PROPERTIES COMPILE_OPTIONS "-O2")
