#pragma once
/// \file Time series as CSV: a header of column names, then one row per record, every value
/// with 10 significant digits ("%.10g"), written atomically (atomic_file.hpp).

#include "core/types.hpp"

#include <string>
#include <vector>

namespace p2f::io {

/// Writes `rows` under the header `columns` to `path`. RunError when it cannot be written.
void write_csv(const std::string& path, const std::vector<std::string>& columns,
               const std::vector<std::vector<Real>>& rows);

}  // namespace p2f::io
