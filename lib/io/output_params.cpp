#include "io/output_params.hpp"

#include "core/error.hpp"

namespace p2f::io {

namespace {

/// The value as shown in a message: a NUL character (which would end the message) as "\0".
std::string shown(const std::string& value) {
  std::string out;
  for (char c : value) out += c == '\0' ? std::string("\\0") : std::string(1, c);
  return out;
}

void check_no_nul(const std::string& key, const std::string& value) {
  if (value.find('\0') != std::string::npos)
    throw input_error({}, key, shown(value), "must not contain a NUL character");
}

}  // namespace

void OutputParams::validate() const {
  if (directory.empty()) throw input_error({}, "output.directory", directory, "must not be empty");
  check_no_nul("output.directory", directory);
  if (name.empty()) throw input_error({}, "output.name", name, "must not be empty");
  check_no_nul("output.name", name);
  if (name.find('/') != std::string::npos)
    throw input_error({}, "output.name", name,
                      "must be a plain file stem without '/'; put folders in output.directory");
  if (name.front() == '.') throw input_error({}, "output.name", name, "must not start with '.'");
}

}  // namespace p2f::io
