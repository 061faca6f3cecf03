# Finds the third-party libraries. Each failure names the Debian package to install
# (scripts/setup installs them all).

macro(p2f_require found package)
  if(NOT ${found})
    message(FATAL_ERROR "pore2field: missing dependency; install the Debian package '${package}' "
                        "(or run scripts/setup)")
  endif()
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
p2f_require(Eigen3_FOUND libeigen3-dev)

find_package(fmt QUIET)
p2f_require(fmt_FOUND libfmt-dev)

find_package(spdlog QUIET)
p2f_require(spdlog_FOUND libspdlog-dev)

find_package(yaml-cpp QUIET)
p2f_require(yaml-cpp_FOUND libyaml-cpp-dev)

find_package(CLI11 QUIET)
p2f_require(CLI11_FOUND libcli11-dev)

find_package(nlohmann_json 3 QUIET)
p2f_require(nlohmann_json_FOUND nlohmann-json3-dev)

find_package(OpenMP QUIET COMPONENTS CXX)
p2f_require(OpenMP_CXX_FOUND "the compiler's OpenMP runtime (libgomp, with gcc)")

find_package(HDF5 QUIET COMPONENTS C)
p2f_require(HDF5_FOUND libhdf5-dev)

if(P2F_BUILD_TESTS)
  find_package(Catch2 2 QUIET)
  p2f_require(Catch2_FOUND catch2)
endif()
