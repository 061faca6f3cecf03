#include "linalg/backend_info.hpp"

#include "linalg/detail/blas.hpp"

#include <HYPRE_config.h>
#include <cholmod.h>
#include <fmt/format.h>

namespace p2f::linalg {

std::string BackendInfo::summary() const {
  return fmt::format("BLAS {} ({}, {} threads); CHOLMOD {}; hypre {}", blas_library, blas_config,
                     blas_threads, cholmod_version, hypre_version);
}

BackendInfo backend_info() {
  BackendInfo info;
  info.blas_library = detail::blas_library_path();
  info.blas_config = detail::blas_config();
  info.blas_threads = detail::blas_threads();
  int version[3] = {0, 0, 0};
  cholmod_l_version(version);
  info.cholmod_version = fmt::format("{}.{}.{}", version[0], version[1], version[2]);
  info.hypre_version = HYPRE_RELEASE_VERSION;
  return info;
}

}  // namespace p2f::linalg
