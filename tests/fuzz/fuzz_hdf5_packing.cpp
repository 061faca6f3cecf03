// libFuzzer target: read_packing on arbitrary bytes as an HDF5 file (seeds: packings pore2field
// wrote). A damaged file may only end in a p2f::InputError; any other exception, a crash or a
// sanitizer report is a bug.
#include "core/error.hpp"
#include "fuzz_input_file.hpp"
#include "io/packing_file.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  p2f::fuzz::prepare_hdf5_once();
  const p2f::fuzz::InputFile file(data, size, "packing.h5");
  try {
    p2f::io::History history;
    const p2f::particles::Packing packing = p2f::io::read_packing(file.path(), &history);
    // What the reader accepts must be a usable packing.
    if (!packing.box.is_valid()) __builtin_trap();
    for (double r : packing.spheres.radius)
      if (!(r > 0) || !std::isfinite(r)) __builtin_trap();
  } catch (const p2f::InputError&) {
  }
  return 0;
}
