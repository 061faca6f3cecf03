#pragma once
/// \file Errors and statuses (docs/code_map.md "Conventions").
///
/// - `InputError`: the user's input is wrong (bad YAML, bad file, bad option). Exit code 2.
/// - `RunError`: a run-time failure that is not the user's input (HDF5 failure, numerical
///   breakdown that cannot be handled). Exit code 1.
/// - `Status`: a numerical outcome that the caller is expected to handle.

#include <stdexcept>
#include <string>
#include <string_view>

namespace p2f {

/// A place in a text input: file and 1-based line and column (0 when unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  /// "file:line:col", "file:line" or "file" depending on what is known.
  std::string str() const;
};

/// Base of all pore2field exceptions.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// Process exit code that the CLI uses for this error.
  virtual int exit_code() const noexcept { return 1; }
};

/// Bad user input (configuration, command line, input files). Exit code 2.
class InputError : public Error {
 public:
  using Error::Error;
  int exit_code() const noexcept override { return 2; }
};

/// Run-time failure that is not attributable to the input. Exit code 1.
class RunError : public Error {
 public:
  using Error::Error;
};

/// Builds the canonical input-error message
/// `file:line:col: key = value (rule)`, e.g.
/// `case.yaml:12:5: dem.time_step = -1e-05 (must be > 0)`.
InputError input_error(const SourceLocation& where, std::string_view key, std::string_view value,
                       std::string_view rule);

/// Outcome of a numerical procedure that may legitimately fail.
enum class StatusCode { ok, not_converged, singular, unstable, degenerate, invalid_input };

/// Result of a numerical procedure: a code and a human-readable message.
struct Status {
  StatusCode code = StatusCode::ok;
  std::string message;

  bool ok() const { return code == StatusCode::ok; }
  static Status success() { return {}; }
  static Status failure(StatusCode c, std::string msg) { return {c, std::move(msg)}; }
};

/// Name of a status code ("ok", "not_converged", ...).
std::string_view to_string(StatusCode code);

}  // namespace p2f
