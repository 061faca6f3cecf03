#pragma once
/// \file Progress reporting for long work.
///
/// On a terminal: a bar redrawn in place on stderr with rate and ETA. Otherwise (pipes, CI,
/// log files): one log line every `log_interval` seconds. Disabled entirely in quiet mode.

#include "core/timer.hpp"

#include <cstdint>
#include <cstdio>
#include <string>

namespace p2f {

/// How progress is shown.
enum class ProgressStyle { automatic, bar, log_lines, none };

/// Reports the progress of `total` units of work (steps, spheres, ...).
class Progress {
 public:
  /// \param label   what is being done ("packing", "solve").
  /// \param total   number of units expected (> 0).
  /// \param unit    name of one unit for the rate ("steps").
  /// \param style   automatic = bar when stderr is a terminal, log lines otherwise;
  ///                none = silent (quiet mode).
  Progress(std::string label, std::int64_t total, std::string unit = "steps",
           ProgressStyle style = ProgressStyle::automatic, double log_interval = 10.0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Sets the number of units done so far; redraws at most ~10 times per second.
  void update(std::int64_t done);
  /// Marks the work as finished and prints the final line.
  void finish();

  /// The style actually used (automatic resolved).
  ProgressStyle style() const { return style_; }
  /// Rate so far [units/s].
  double rate() const;
  /// Estimated remaining time [s] (negative when unknown).
  double eta_seconds() const;
  /// The text of the current bar or log line (used by tests and by the renderer).
  std::string line() const;

 private:
  std::string label_;
  std::string unit_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  ProgressStyle style_;
  double log_interval_;
  double last_draw_ = -1.0;
  bool finished_ = false;
  Stopwatch clock_;
};

}  // namespace p2f
