#pragma once
/// \file Typed reading and writing of HDF5 datasets and attributes (private to lib/io).
///
/// Files store float64 as IEEE little-endian, integers as int64 little-endian, strings as
/// fixed-length UTF-8 (variable-length strings are refused on read: their heap has no
/// checksum). Non-empty arrays are chunked with the Fletcher-32 checksum. Every dataset
/// written here carries a `units` string attribute (SI symbol, "1" for dimensionless).

#include "core/types.hpp"
#include "io/detail/hdf5_handles.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace p2f::io::detail {

/// Dimensions of a dataset, slowest first.
using Shape = std::vector<hsize_t>;

/// What a dataset holds, without reading it.
struct DatasetInfo {
  Shape shape;                          ///< Dimensions (empty for a scalar).
  H5T_class_t type_class = H5T_NO_CLASS;  ///< H5T_FLOAT, H5T_INTEGER, H5T_STRING, ...
  std::size_t type_size = 0;            ///< Bytes per element.
  std::string units;                    ///< The `units` attribute, empty when absent.

  /// Number of elements (product of the dimensions, 1 for a scalar).
  hsize_t n_elements() const;
};

/// Shape, type and units of the dataset `name` under `loc`.
DatasetInfo dataset_info(hid_t loc, const std::string& name);
/// "(3)", "(100, 3)", "scalar".
std::string shape_str(const Shape& shape);

/// Writes a float64 dataset of `shape` (data has the product of the dimensions) with `units`.
void write_doubles(hid_t loc, const std::string& name, const double* data, const Shape& shape,
                   std::string_view units);
/// Writes an int64 dataset of `shape` with `units`.
void write_int64s(hid_t loc, const std::string& name, const std::int64_t* data,
                  const Shape& shape, std::string_view units);
/// Writes a scalar fixed-length UTF-8 string dataset.
void write_string_dataset(hid_t loc, const std::string& name, std::string_view value);

/// Reads a numeric dataset as float64 (HDF5 converts other numeric types), row-major.
std::vector<double> read_doubles(hid_t loc, const std::string& name);
/// Reads a numeric dataset as int64, row-major.
std::vector<std::int64_t> read_int64s(hid_t loc, const std::string& name);
/// Reads a scalar fixed-length string dataset.
std::string read_string_dataset(hid_t loc, const std::string& name);

/// Creates a scalar attribute on the object `obj`.
void set_string_attribute(hid_t obj, const std::string& name, std::string_view value);
void set_double_attribute(hid_t obj, const std::string& name, double value);
void set_int_attribute(hid_t obj, const std::string& name, std::int64_t value);

/// Reads a scalar attribute of `obj`; nullopt when it is absent or of another kind.
std::optional<std::string> string_attribute(hid_t obj, const std::string& name);
std::optional<double> double_attribute(hid_t obj, const std::string& name);
std::optional<std::int64_t> int_attribute(hid_t obj, const std::string& name);

/// True when `name` can name one link inside a group: non-empty, not ".", without '/'.
bool is_link_name(std::string_view name);

/// A link inside a group.
struct Child {
  std::string name;  ///< Link name.
  ObjectKind kind = ObjectKind::none;
};
/// The links of a group in increasing name order.
std::vector<Child> children(hid_t group);

/// Vectors as an (n, 3) row-major array, and back.
std::vector<double> flatten(const std::vector<Vec3>& v);
std::vector<Vec3> unflatten(const std::vector<double>& flat);

}  // namespace p2f::io::detail
