#include "core/provenance.hpp"

#include "core/build_info.hpp"

#include <unistd.h>

#include <array>
#include <ctime>

namespace p2f {

namespace {

std::string quote_argument(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`") == std::string::npos) return arg;
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

std::string utc_now_iso8601() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf.data();
}

Provenance Provenance::current(int argc, const char* const* argv) {
  Provenance p;
  p.version = p2f::version();
  p.git_commit = p2f::git_commit();
  for (int i = 0; i < argc; ++i) {
    if (i > 0) p.command_line += ' ';
    p.command_line += quote_argument(argv[i]);
  }
  p.date = utc_now_iso8601();
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) == 0) p.host = host.data();
  return p;
}

}  // namespace p2f
