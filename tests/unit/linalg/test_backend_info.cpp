// What linalg/backend_info.hpp reports about the libraries in this process.

#include "linalg/backend_info.hpp"

#include <catch2/catch.hpp>

using namespace p2f::linalg;

TEST_CASE("linalg: CHOLMOD's BLAS is OpenBLAS", "[linalg]") {
  const BackendInfo info = backend_info();
  INFO(info.summary());
  // The library that dgemm_ resolves to, whatever Debian's libblas.so.3 alternative says.
  CHECK_THAT(info.blas_library, Catch::Contains("openblas"));
  CHECK_THAT(info.blas_config, Catch::StartsWith("OpenBLAS"));
  CHECK(info.blas_threads >= 1);
}

TEST_CASE("linalg: the library versions are reported", "[linalg]") {
  const BackendInfo info = backend_info();
  CHECK_THAT(info.cholmod_version, Catch::Matches(R"(\d+\.\d+\.\d+)"));
  CHECK_THAT(info.hypre_version, Catch::Matches(R"(\d+\.\d+\.\d+)"));
  CHECK_THAT(info.summary(), Catch::Contains("CHOLMOD " + info.cholmod_version));
}
