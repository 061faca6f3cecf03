// libFuzzer target: parse_packing_text on arbitrary bytes. A malformed input may only end in a
// p2f::InputError; any other exception, a crash or a sanitizer report is a bug.
#include "core/error.hpp"
#include "io/packing_file.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const p2f::particles::Packing packing = p2f::io::parse_packing_text(text, "<fuzz>");
    // What the parser accepts must be a usable packing.
    if (packing.spheres.empty() || !packing.box.is_valid()) __builtin_trap();
    for (double r : packing.spheres.radius)
      if (!(r > 0)) __builtin_trap();
  } catch (const p2f::InputError&) {
  }
  return 0;
}
