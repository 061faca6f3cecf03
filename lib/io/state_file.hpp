#pragma once
/// \file Described state structs (core/state_fields.hpp) in HDF5 groups: one group per
/// described struct, one dataset per leaf with its `units` attribute, so that the file layout
/// is the structs' descriptions and nothing else.
///
/// Leaves: Real and Vec3 and std::array<Real, N> as float64 of shape (), (3), (N); bool and
/// integers as int64 (), read back with their type's range checked; enums as their name
/// (a string dataset, `enum_names(E)`); std::string as a string; std::vector<Real> (k),
/// std::vector<Vec3> (k, 3), integer vectors (k) int64, tables std::vector<std::vector<Real>>
/// (rows, columns). Doubles are stored as they are, so a round trip is bit-exact. A
/// std::optional member is a group that is present or not.
///
/// Reading checks each dataset's type, rank and units and names the file and the dataset in
/// every error ("c.h5: /pairs/shear = shape (4) (must have shape (k, 3))"); the extents
/// (one per sphere, ...) are the struct's own rules, checked by its validate().

#include "core/state_fields.hpp"
#include "core/types.hpp"

#include <array>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace p2f::io {

/// Writes described structs as HDF5 groups (see the file comment) into an open file.
class StateWriter {
 public:
  /// Writes under the group `path` ("" for the root) of the open HDF5 file `file` (a hid_t).
  StateWriter(std::int64_t file, std::string path) : file_(file), path_(std::move(path)) {}

  void field(std::string_view name, const Real& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, const Vec3& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, const bool& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, const std::string& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, const std::vector<Real>& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, const std::vector<Vec3>& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, const std::vector<std::vector<Real>>& v, const char* units,
             state::Per = state::Per::one);
  template <std::integral T>
    requires(!std::same_as<T, bool>)
  void field(std::string_view name, const T& v, const char* units, state::Per = state::Per::one) {
    integers(name, {static_cast<std::int64_t>(v)}, true, units);
  }
  template <std::integral T>
  void field(std::string_view name, const std::vector<T>& v, const char* units, state::Per = state::Per::one) {
    integers(name, std::vector<std::int64_t>(v.begin(), v.end()), false, units);
  }
  template <class E>
    requires std::is_enum_v<E>
  void field(std::string_view name, const E& v, const char* units, state::Per = state::Per::one) {
    field(name, enum_names(v).at(static_cast<std::size_t>(v)), units);
  }
  template <std::size_t N>
  void field(std::string_view name, const std::array<Real, N>& v, const char* units, state::Per = state::Per::one) {
    reals(name, v.data(), N, units);
  }

  template <class S>
  void group(std::string_view name, const S& s) {
    StateWriter sub = child(name);
    describe(s, sub);
  }
  template <class S>
  void optional(std::string_view name, const std::optional<S>& s) {
    if (s) group(name, *s);
  }

 private:
  std::string full(std::string_view name) const;
  StateWriter child(std::string_view name);
  void reals(std::string_view name, const double* data, std::size_t n, const char* units);
  void integers(std::string_view name, const std::vector<std::int64_t>& v, bool scalar, const char* units);

  std::int64_t file_ = -1;  ///< HDF5 file identifier (hid_t), not owned.
  std::string path_;         ///< The group's path in the file ("" for the root).
};

/// Fills described structs from HDF5 groups written by StateWriter; InputError naming the file
/// and the dataset when one is missing or of the wrong type, rank, units or range.
class StateReader {
 public:
  /// Reads under the group `path` ("" for the root) of the open HDF5 file `file_id` (a hid_t),
  /// whose path `file` the messages name.
  StateReader(std::int64_t file_id, std::string file, std::string path)
      : file_id_(file_id), file_(std::move(file)), path_(std::move(path)) {}

  void field(std::string_view name, Real& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, Vec3& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, bool& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, std::string& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, std::vector<Real>& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, std::vector<Vec3>& v, const char* units, state::Per = state::Per::one);
  void field(std::string_view name, std::vector<std::vector<Real>>& v, const char* units,
             state::Per = state::Per::one);
  template <std::integral T>
    requires(!std::same_as<T, bool>)
  void field(std::string_view name, T& v, const char* units, state::Per = state::Per::one) {
    v = static_cast<T>(integers(name, true, units, range_of<T>())[0]);
  }
  template <std::integral T>
  void field(std::string_view name, std::vector<T>& v, const char* units, state::Per = state::Per::one) {
    const std::vector<std::int64_t> wide = integers(name, false, units, range_of<T>());
    v.assign(wide.begin(), wide.end());
  }
  template <class E>
    requires std::is_enum_v<E>
  void field(std::string_view name, E& v, const char* units, state::Per = state::Per::one) {
    v = static_cast<E>(choice(name, enum_names(v), units));
  }
  template <std::size_t N>
  void field(std::string_view name, std::array<Real, N>& v, const char* units, state::Per = state::Per::one) {
    const std::vector<double> r = reals(name, N, units);
    for (std::size_t i = 0; i < N; ++i) v[i] = r[i];
  }

  template <class S>
  void group(std::string_view name, S& s) {
    StateReader sub = child(name);
    describe(s, sub);
  }
  template <class S>
  void optional(std::string_view name, std::optional<S>& s) {
    s.reset();
    if (!has_group(name)) return;
    s.emplace();
    group(name, *s);
  }

 private:
  std::string full(std::string_view name) const;
  struct Range {
    std::int64_t lo, hi;
  };
  /// The values of T that an int64 can hold.
  template <class T>
  static Range range_of() {
    constexpr std::int64_t top = std::numeric_limits<std::int64_t>::max();
    return {static_cast<std::int64_t>(std::numeric_limits<T>::min()),
            std::cmp_less(top, std::numeric_limits<T>::max()) ? top
                                                              : static_cast<std::int64_t>(std::numeric_limits<T>::max())};
  }
  StateReader child(std::string_view name);
  bool has_group(std::string_view name) const;
  /// The float64 dataset `name`: exactly `n` values when n > 0 (a fixed-size leaf), else any
  /// 1-dimensional length.
  std::vector<double> reals(std::string_view name, std::size_t n, const char* units);
  std::vector<std::int64_t> integers(std::string_view name, bool scalar, const char* units, Range range);
  std::size_t choice(std::string_view name, const std::vector<std::string>& names, const char* units);

  std::int64_t file_id_ = -1;  ///< HDF5 file identifier (hid_t), not owned.
  std::string file_;           ///< The file's path, for messages.
  std::string path_;         ///< The group's path in the file ("" for the root).
};

}  // namespace p2f::io
