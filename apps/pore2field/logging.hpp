#pragma once
/// \file Logging set-up of the command-line program (spdlog).

#include "core/progress.hpp"

#include <string>

namespace p2f::app {

/// What -v / -q asked for.
struct Verbosity {
  int verbose = 0;     ///< Number of -v flags: 1 = debug, 2 = trace.
  bool quiet = false;  ///< -q: warnings and errors only, no progress display.

  /// Progress style that goes with this verbosity and stderr.
  ProgressStyle progress_style() const { return quiet ? ProgressStyle::none : ProgressStyle::automatic; }
};

/// Installs the default logger: stderr, level from `v`.
void setup_logging(const Verbosity& v);

/// Adds a log file sink (everything at debug level and above) to the default logger.
/// Creates the folder when missing.
void add_log_file(const std::string& path);

}  // namespace p2f::app
