/// \file The memory floor of a back-substitution: how fast one core reads a buffer of a given
/// size (a factor's values) with a vectorised sum, repeated so that the buffer stays in the
/// caches it fits.
///
/// Usage: bench_stream [bytes ...]       (default: 0.8e6 1.6e6 3.2e6 6.4e6 32e6)
/// Prints one CSV row per size: bytes, microseconds per pass, GB/s. Two passes over a factor of
/// B bytes (the forward and the backward sweep) cannot take less than 2 B / rate.
/// Arguments are parsed by CLI11 (--help describes them); a malformed one is an error (exit
/// code 2).

#include "bench_cli.hpp"
#include <optional>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace {

/// Sum in 8 independent lanes: no dependency chain on one accumulator, so the compiler
/// vectorises it without reassociating anything itself.
double lane_sum(const double* a, std::size_t n) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (std::size_t k = 0; k < 8; ++k) s[k] += a[i + k];
  for (; i < n; ++i) s[0] += a[i];
  return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes;
  CLI::App app{"bench_stream: how fast one core reads a buffer of each size; one CSV row per size"};
  app.add_option("bytes", sizes, "Buffer sizes [bytes] (default: 0.8e6 1.6e6 3.2e6 6.4e6 32e6)");
  if (const std::optional<int> rc = p2f::bench::parse_arguments(app, argc, argv)) return *rc;
  if (sizes.empty()) sizes = {0.8e6, 1.6e6, 3.2e6, 6.4e6, 32e6};
  fmt::print("bytes,us_per_pass,gb_per_s\n");
  for (const double bytes : sizes) {
    const auto n = static_cast<std::size_t>(bytes / 8);
    std::vector<double> a(n, 1.0);
    const int passes = static_cast<int>(std::max(20.0, 4e9 / bytes));
    double sink = 0.0;
    for (int i = 0; i < passes / 10; ++i) sink += lane_sum(a.data(), n);  // warm-up
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < passes; ++i) {
      sink += lane_sum(a.data(), n);
      a[static_cast<std::size_t>(i) % n] += 1e-300;  // the sums cannot be hoisted
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / passes;
    fmt::print("{:.0f},{:.2f},{:.1f}\n", static_cast<double>(n * 8), s * 1e6, static_cast<double>(n * 8) / s / 1e9);
    if (sink == 0.0) return 1;
  }
  return 0;
}
