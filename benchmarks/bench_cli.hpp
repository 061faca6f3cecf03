#pragma once
/// \file The benchmarks' argument parsing, as the program's: CLI11 prints its message and the
/// benchmark exits with 0 after --help, 2 on bad arguments.

#include <CLI/CLI.hpp>

#include <optional>

namespace p2f::bench {

/// Parses `argv` into `app`; the exit code when the benchmark is to stop, nothing to go on.
inline std::optional<int> parse_arguments(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return std::nullopt;
}

}  // namespace p2f::bench
