#pragma once
/// \file Where an output file came from: stored in every file pore2field writes.

#include <string>

namespace p2f {

/// Provenance of an output: who made it, from what, when.
struct Provenance {
  std::string version;       ///< pore2field version.
  std::string git_commit;    ///< Source commit.
  std::string command_line;  ///< The full command line, arguments quoted where needed.
  std::string date;          ///< ISO 8601 UTC creation time, e.g. 2026-12-14T18:06:57Z.
  std::string host;          ///< Host name of the machine.

  /// Provenance of the running process, built from its arguments.
  static Provenance current(int argc, const char* const* argv);
};

/// Current UTC time in ISO 8601 ("2026-12-14T18:06:57Z").
std::string utc_now_iso8601();

}  // namespace p2f
