// Described state structs in HDF5 groups (state_file.hpp): one dataset per leaf.
#include "io/state_file.hpp"

#include "core/error.hpp"
#include "io/detail/file_format.hpp"
#include "io/detail/hdf5_data.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace p2f::io {

static_assert(std::is_same_v<hid_t, std::int64_t>, "the state files keep hid_t as int64");

using detail::DatasetInfo;
using detail::Shape;

// ---- writing ---------------------------------------------------------------

std::string StateWriter::full(std::string_view name) const { return path_ + "/" + std::string(name); }

StateWriter StateWriter::child(std::string_view name) {
  detail::create_group(file_, full(name));
  return StateWriter(file_, full(name));
}

void StateWriter::reals(std::string_view name, const double* data, std::size_t n, const char* units) {
  detail::write_doubles(file_, full(name), data, {n}, units);
}

void StateWriter::integers(std::string_view name, const std::vector<std::int64_t>& v, bool scalar,
                           const char* units) {
  detail::write_int64s(file_, full(name), v.data(), scalar ? Shape{} : Shape{v.size()}, units);
}

void StateWriter::field(std::string_view name, const Real& v, const char* units, state::Per) {
  detail::write_doubles(file_, full(name), &v, {}, units);
}

void StateWriter::field(std::string_view name, const Vec3& v, const char* units, state::Per) {
  reals(name, v.data(), 3, units);
}

void StateWriter::field(std::string_view name, const bool& v, const char* units, state::Per) {
  integers(name, {v ? 1 : 0}, true, units);
}

void StateWriter::field(std::string_view name, const std::string& v, const char* units, state::Per) {
  if (v.find('\0') != std::string::npos)
    throw RunError(fmt::format("state '{}' must not contain NUL characters", name));
  const std::string n = full(name);
  detail::write_string_dataset(file_, n, v);
  detail::Handle dataset = detail::open_dataset(file_, n);
  detail::set_string_attribute(dataset.get(), "units", units);
}

void StateWriter::field(std::string_view name, const std::vector<Real>& v, const char* units, state::Per) {
  reals(name, v.data(), v.size(), units);
}

void StateWriter::field(std::string_view name, const std::vector<Vec3>& v, const char* units, state::Per) {
  const std::vector<double> flat = detail::flatten(v);
  detail::write_doubles(file_, full(name), flat.data(), {v.size(), 3}, units);
}

void StateWriter::field(std::string_view name, const std::vector<std::vector<Real>>& v, const char* units,
                        state::Per) {
  const std::size_t columns = v.empty() ? 0 : v.front().size();
  std::vector<double> flat;
  flat.reserve(v.size() * columns);
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (v[r].size() != columns)
      throw RunError(fmt::format("state '{}': row {} has {} values, row 0 has {} (a table has rows of equal length)",
                                 name, r, v[r].size(), columns));
    flat.insert(flat.end(), v[r].begin(), v[r].end());
  }
  detail::write_doubles(file_, full(name), flat.data(), {v.size(), columns}, units);
}

// ---- reading ---------------------------------------------------------------

namespace {

/// The dataset at `full` in `file_id` (`file`, for messages) of type class `cls`, rank `rank`
/// and `units`; InputError naming the file and the dataset otherwise.
DatasetInfo require(hid_t file_id, const std::string& file, const std::string& full, H5T_class_t cls,
                    std::size_t rank, const char* units) {
  const DatasetInfo info = detail::require_dataset(file_id, file, full, cls);
  if (info.shape.size() != rank)
    throw input_error({file}, full, "shape " + detail::shape_str(info.shape),
                      fmt::format("must be {}", rank == 0 ? std::string("a scalar") : fmt::format("{}-dimensional", rank)));
  if (info.units != units)
    throw input_error({file}, full + "@units", info.units.empty() ? std::string("(none)") : info.units,
                      fmt::format("must be \"{}\"", units));
  return info;
}

}  // namespace

std::string StateReader::full(std::string_view name) const { return path_ + "/" + std::string(name); }

StateReader StateReader::child(std::string_view name) {
  if (!has_group(name)) throw input_error({file_}, "", full(name), "missing group");
  return StateReader(file_id_, file_, full(name));
}

bool StateReader::has_group(std::string_view name) const {
  return detail::object_kind(file_id_, full(name)) == detail::ObjectKind::group;
}

std::vector<double> StateReader::reals(std::string_view name, std::size_t n, const char* units) {
  const std::string nm = full(name);
  const DatasetInfo info = require(file_id_, file_, nm, H5T_FLOAT, 1, units);
  if (n > 0 && info.shape[0] != n)
    throw input_error({file_}, nm, "shape " + detail::shape_str(info.shape), fmt::format("must have shape ({})", n));
  return detail::read_doubles(file_id_, nm);
}

std::vector<std::int64_t> StateReader::integers(std::string_view name, bool scalar, const char* units, Range range) {
  const std::string nm = full(name);
  require(file_id_, file_, nm, H5T_INTEGER, scalar ? 0 : 1, units);
  std::vector<std::int64_t> v = detail::read_int64s(file_id_, nm);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] < range.lo || v[i] > range.hi)
      throw input_error({file_}, scalar ? nm : fmt::format("{}[{}]", nm, i), std::to_string(v[i]),
                        fmt::format("must be in [{}, {}]", range.lo, range.hi));
  return v;
}

std::size_t StateReader::choice(std::string_view name, const std::vector<std::string>& names, const char* units) {
  std::string text;
  field(name, text, units);
  const auto it = std::find(names.begin(), names.end(), text);
  if (it == names.end())
    throw input_error({file_}, full(name), text,
                      fmt::format("must be one of: {}", fmt::join(names, ", ")));
  return static_cast<std::size_t>(it - names.begin());
}

void StateReader::field(std::string_view name, Real& v, const char* units, state::Per) {
  const std::string nm = full(name);
  require(file_id_, file_, nm, H5T_FLOAT, 0, units);
  v = detail::read_doubles(file_id_, nm)[0];
}

void StateReader::field(std::string_view name, Vec3& v, const char* units, state::Per) {
  const std::vector<double> r = reals(name, 3, units);
  v = Vec3(r[0], r[1], r[2]);
}

void StateReader::field(std::string_view name, bool& v, const char* units, state::Per) {
  v = integers(name, true, units, {0, 1})[0] == 1;
}

void StateReader::field(std::string_view name, std::string& v, const char* units, state::Per) {
  const std::string nm = full(name);
  require(file_id_, file_, nm, H5T_STRING, 0, units);
  v = detail::read_string_dataset(file_id_, nm);
}

void StateReader::field(std::string_view name, std::vector<Real>& v, const char* units, state::Per) {
  v = reals(name, 0, units);
}

void StateReader::field(std::string_view name, std::vector<Vec3>& v, const char* units, state::Per) {
  const std::string nm = full(name);
  const DatasetInfo info = require(file_id_, file_, nm, H5T_FLOAT, 2, units);
  if (info.shape[1] != 3)
    throw input_error({file_}, nm, "shape " + detail::shape_str(info.shape), "must have shape (k, 3)");
  v = detail::unflatten(detail::read_doubles(file_id_, nm));
}

void StateReader::field(std::string_view name, std::vector<std::vector<Real>>& v, const char* units, state::Per) {
  const std::string nm = full(name);
  const DatasetInfo info = require(file_id_, file_, nm, H5T_FLOAT, 2, units);
  const std::vector<double> flat = detail::read_doubles(file_id_, nm);
  const auto rows = static_cast<std::size_t>(info.shape[0]), columns = static_cast<std::size_t>(info.shape[1]);
  v.assign(rows, {});
  for (std::size_t r = 0; r < rows; ++r)
    v[r].assign(flat.begin() + static_cast<std::ptrdiff_t>(r * columns),
                flat.begin() + static_cast<std::ptrdiff_t>((r + 1) * columns));
}

}  // namespace p2f::io
