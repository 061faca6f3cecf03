#pragma once
/// \file What the linear solvers run on, for `pore2field info`, logs and benchmark metadata.

#include <string>

namespace p2f::linalg {

/// Versions and run-time configuration of the linear-algebra libraries.
struct BackendInfo {
  /// Shared library that provides the BLAS CHOLMOD calls (e.g.
  /// `/lib/x86_64-linux-gnu/libopenblas.so.0`).
  std::string blas_library;
  /// OpenBLAS build description (version, CPU kernel, threading model).
  std::string blas_config;
  /// OpenBLAS threads in use [-].
  int blas_threads = 0;
  /// CHOLMOD version "major.minor.patch" of the library loaded.
  std::string cholmod_version;
  /// hypre version "major.minor.patch" of the headers built against.
  std::string hypre_version;

  /// One line: `BLAS <library> (<config>, <n> threads); CHOLMOD <v>; hypre <v>`.
  std::string summary() const;
};

/// Queries the libraries; starts nothing (MPI is not initialised).
BackendInfo backend_info();

}  // namespace p2f::linalg
