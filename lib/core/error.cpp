#include "core/error.hpp"

#include <fmt/format.h>

namespace p2f {

std::string SourceLocation::str() const {
  if (line > 0 && column > 0) return fmt::format("{}:{}:{}", file, line, column);
  if (line > 0) return fmt::format("{}:{}", file, line);
  return file;
}

InputError input_error(const SourceLocation& where, std::string_view key, std::string_view value,
                       std::string_view rule) {
  std::string msg = where.str();
  if (!msg.empty()) msg += ": ";
  if (!key.empty()) {
    msg += fmt::format("{} = {} ({})", key, value.empty() ? "\"\"" : value, rule);
  } else if (!value.empty()) {
    msg += fmt::format("'{}' ({})", value, rule);
  } else {
    msg += rule;
  }
  return InputError(msg);
}

std::string_view to_string(StatusCode code) {
  switch (code) {
    case StatusCode::ok: return "ok";
    case StatusCode::not_converged: return "not_converged";
    case StatusCode::singular: return "singular";
    case StatusCode::unstable: return "unstable";
    case StatusCode::degenerate: return "degenerate";
    case StatusCode::invalid_input: return "invalid_input";
  }
  return "unknown";
}

}  // namespace p2f
