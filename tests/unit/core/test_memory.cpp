// Sizes checked against the machine before allocating (core/memory.hpp).
#include "core/error.hpp"
#include "core/memory.hpp"

#include <catch2/catch.hpp>
#include <unistd.h>

using namespace p2f;

TEST_CASE("memory: the machine's physical memory is read", "[core]") {
  const std::uint64_t m = physical_memory_bytes();
  CHECK(m == static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE)));
  CHECK(m > (std::uint64_t{64} << 20));
}

TEST_CASE("memory: a size the machine cannot hold is an InputError naming it", "[core]") {
  const std::uint64_t m = physical_memory_bytes();
  CHECK_NOTHROW(check_fits_in_memory("small", 1000, 8));
  CHECK_NOTHROW(check_fits_in_memory("exactly the memory", m / 8, 8));
  try {
    check_fits_in_memory("cloud.n = 1e12", 1000000000000, 500);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::StartsWith("cloud.n = 1e12: 1e+12 items of 500 bytes (5e+05 GB), more than this "
                                           "machine's memory ("));
  }
  // Past 64 bits in bytes: still refused, not wrapped around.
  CHECK_THROWS_AS(check_fits_in_memory("huge", ~std::uint64_t{0}, ~std::uint64_t{0}), InputError);
}
