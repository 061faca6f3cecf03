#include "core/memory.hpp"

#include "core/error.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace p2f {

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

void check_fits_in_memory(std::string_view what, std::uint64_t count, std::uint64_t bytes_each) {
  const long double bytes = static_cast<long double>(count) * static_cast<long double>(bytes_each);
  const std::uint64_t memory = physical_memory_bytes();
  if (memory == 0 || bytes <= static_cast<long double>(memory)) return;
  throw InputError(fmt::format("{}: {:.3g} items of {} bytes ({:.3g} GB), more than this machine's "
                          "memory ({:.3g} GB)",
                          what, static_cast<double>(count), bytes_each,
                          static_cast<double>(bytes) / 1e9, static_cast<double>(memory) / 1e9));
}

}  // namespace p2f
