#pragma once
/// \file The BLAS behind CHOLMOD's supernodal kernels: OpenBLAS, linked directly (see
/// cmake/P2FLinalgDependencies.cmake), so its thread count can be set and checked.

#include <string>

namespace p2f::linalg::detail {

/// Sets OpenBLAS's thread count process-wide when `threads` > 0; does nothing for 0.
void set_blas_threads(int threads);

/// OpenBLAS's current thread count [-].
int blas_threads();

/// Path of the shared library that provides `dgemm_` in this process ("" when unknown).
std::string blas_library_path();

/// OpenBLAS's build description (version, kernel, threading), from openblas_get_config().
std::string blas_config();

}  // namespace p2f::linalg::detail
