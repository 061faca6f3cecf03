#pragma once
/// \file What this machine can hold: sizes declared by a file or asked by a configuration are
/// checked against it before anything is allocated.

#include <cstdint>
#include <string_view>

namespace p2f {

/// Physical memory of this machine [bytes] (0 where unknown).
std::uint64_t physical_memory_bytes();

/// Throws p2f::InputError naming `what`, the count and the bytes when `count` items of `bytes_each`
/// exceed this machine's physical memory (or overflow 64 bits): "the fluid lattice: 3.1e+10
/// items of 8 bytes (248 GB), more than this machine's memory (25.2 GB)".
void check_fits_in_memory(std::string_view what, std::uint64_t count, std::uint64_t bytes_each);

}  // namespace p2f
