// Sanitizer set-up of every test executable (linked through p2f_catch_main); compiled to
// nothing without AddressSanitizer.
//
// Open MPI, which hypre needs, keeps allocations from MPI_Init to exit in its libraries and in
// the MCA plugins it dlopens. Two consequences, both handled here and nowhere else:
// - LeakSanitizer reports them: tests/lsan.supp suppresses leaks whose stack passes through
//   those libraries only. Matching needs whole stacks, hence the slow unwinder (Open MPI is
//   built without frame pointers). ASAN_OPTIONS / LSAN_OPTIONS in the environment still
//   override these defaults.
// - During MPI_Init, hwloc loads its OpenCL plugin, whose libOpenCL allocates dynamic TLS, and
//   unloads it again; at exit LeakSanitizer (GCC 12, glibc 2.36) scans the stale dynamic-TLS
//   entry and crashes ("Tracer caught signal 11", "LeakSanitizer has encountered a fatal
//   error"). Not loading hwloc's GPU plugins (useless to a one-rank CPU solver) avoids that.

#if defined(__SANITIZE_ADDRESS__)
#define P2F_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define P2F_TEST_ASAN 1
#endif
#endif

#ifdef P2F_TEST_ASAN

#ifndef P2F_SOURCE_DIR
#error "P2F_SOURCE_DIR must name the source tree (tests/CMakeLists.txt defines it)"
#endif

#include <cstdlib>

extern "C" {

__attribute__((visibility("default"), used)) const char* __asan_default_options() {
  return "fast_unwind_on_malloc=0";
}

__attribute__((visibility("default"), used)) const char* __lsan_default_options() {
  return "suppressions=" P2F_SOURCE_DIR "/tests/lsan.supp:print_suppressions=0";
}

}  // extern "C"

namespace {

// Runs before main(), so before the first AMG solver starts MPI; keeps a user's own setting.
const bool hwloc_gpu_plugins_off =
    setenv("HWLOC_PLUGINS_BLACKLIST", "hwloc_opencl,hwloc_gl", /*overwrite=*/0) == 0;

}  // namespace

#endif  // P2F_TEST_ASAN
