#pragma once
/// \file Wall-clock timers for phase reports ("read 0.1 s, triangulate 2.3 s, ...").

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace p2f {

/// Measures elapsed wall-clock time since construction or the last restart().
class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void restart() { start_ = Clock::now(); }
  /// Elapsed time [s].
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

/// Accumulates named phase durations in the order they first appear.
class PhaseTimes {
 public:
  /// Adds `seconds` to phase `name` (created on first use).
  void add(const std::string& name, double seconds);
  /// Duration of `name` [s], 0 when absent.
  double get(const std::string& name) const;
  /// Sum of all phases [s].
  double total() const;
  const std::vector<std::pair<std::string, double>>& phases() const { return phases_; }

 private:
  std::vector<std::pair<std::string, double>> phases_;
};

/// Peak resident memory of this process so far [bytes] (0 where unknown).
long long peak_memory_bytes();

}  // namespace p2f
