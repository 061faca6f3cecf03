// libFuzzer target: the quantity parser ("0.5 mm", "1e4 Pa", "3 kg*m^-1*s^-2"). What it accepts
// is finite, and written back in SI ("<value> <si_unit>") it parses to the same dimension and,
// to the last bit, the same value.
#include "core/units.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const p2f::units::ParseResult r = p2f::units::parse_quantity(text);
  if (!r.quantity) {
    if (r.error.empty()) __builtin_trap();  // a refusal says why
    return 0;
  }
  const p2f::units::Quantity q = *r.quantity;
  if (!std::isfinite(q.value)) __builtin_trap();
  const std::string unit = p2f::units::si_unit(q.dimension);
  const std::string back = unit.empty() ? fmt::format("{:.17g}", q.value)
                                        : fmt::format("{:.17g} {}", q.value, unit);
  const p2f::units::ParseResult again = p2f::units::parse_quantity(back);
  if (!again.quantity || !(again.quantity->dimension == q.dimension)) __builtin_trap();
  if (again.quantity->value != q.value) __builtin_trap();
  return 0;
}
