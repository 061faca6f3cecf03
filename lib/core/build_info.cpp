#include "core/build_info.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <spdlog/version.h>

#ifndef P2F_VERSION
#error "P2F_VERSION must be defined by the build"
#endif
#ifndef P2F_GIT_COMMIT
#error "P2F_GIT_COMMIT must be defined by the build"
#endif

namespace p2f {

std::string version() { return P2F_VERSION; }
std::string git_commit() { return P2F_GIT_COMMIT; }

std::string compiler() {
#if defined(__clang__)
  return fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  return fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  return "unknown compiler";
#endif
}

std::vector<std::pair<std::string, std::string>> core_dependency_versions() {
  return {
      {"Eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
      {"spdlog", fmt::format("{}.{}.{}", SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH)},
  };
}

}  // namespace p2f
