#include "core/timer.hpp"

#include <sys/resource.h>

namespace p2f {

void PhaseTimes::add(const std::string& name, double seconds) {
  for (auto& [n, s] : phases_) {
    if (n == name) {
      s += seconds;
      return;
    }
  }
  phases_.emplace_back(name, seconds);
}

double PhaseTimes::get(const std::string& name) const {
  for (const auto& [n, s] : phases_)
    if (n == name) return s;
  return 0.0;
}

double PhaseTimes::total() const {
  double t = 0.0;
  for (const auto& p : phases_) t += p.second;
  return t;
}

long long peak_memory_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<long long>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
}

}  // namespace p2f
