#include "linalg/detail/blas.hpp"

#include <dlfcn.h>

extern "C" {
// OpenBLAS's own API (cblas.h is not included: it would also declare the whole CBLAS).
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
char* openblas_get_config(void);
}

namespace p2f::linalg::detail {

void set_blas_threads(int threads) {
  if (threads > 0) openblas_set_num_threads(threads);
}

int blas_threads() { return openblas_get_num_threads(); }

std::string blas_library_path() {
  // The definition the dynamic linker binds CHOLMOD's calls to: the first in the global scope.
  void* symbol = dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info info{};
  if (symbol == nullptr || dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) return "";
  return info.dli_fname;
}

std::string blas_config() {
  const char* config = openblas_get_config();
  return config != nullptr ? config : "";
}

}  // namespace p2f::linalg::detail
