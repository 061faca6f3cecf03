#pragma once
/// \file What this binary is: version, commit, compiler, dependency versions.

#include <string>
#include <utility>
#include <vector>

namespace p2f {

/// Version string, e.g. "0.1.0".
std::string version();
/// Short git commit of the source tree at configure time ("unknown" outside git).
std::string git_commit();
/// Compiler name and version.
std::string compiler();
/// Header versions of the libraries linked into core (Eigen, fmt, spdlog). Modules that own
/// other libraries report theirs through their own functions (io::hdf5_version(), ...).
std::vector<std::pair<std::string, std::string>> core_dependency_versions();

}  // namespace p2f
