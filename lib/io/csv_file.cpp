#include "io/csv_file.hpp"

#include "io/atomic_file.hpp"

#include <fmt/format.h>

#include <sstream>

namespace p2f::io {

void write_csv(const std::string& path, const std::vector<std::string>& columns,
               const std::vector<std::vector<Real>>& rows) {
  std::ostringstream s;
  for (std::size_t c = 0; c < columns.size(); ++c) s << (c ? "," : "") << columns[c];
  s << "\n";
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) s << (c ? "," : "") << fmt::format("{:.10g}", r[c]);
    s << "\n";
  }
  write_text_file_atomically(path, s.str());
}

}  // namespace p2f::io
