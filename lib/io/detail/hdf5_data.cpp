#include "io/detail/hdf5_data.hpp"

#include "core/memory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cstring>
#include <functional>
#include <limits>

namespace p2f::io::detail {

namespace {

/// The longest string read from a file: far above any that pore2field writes (a resolved
/// configuration is a few kB), far below what a damaged size field can claim.
constexpr std::size_t kMaxStringBytes = std::size_t{16} << 20;

/// Reads into a buffer with the given memory type (H5Aread or H5Dread behind it).
using ReadFn = std::function<herr_t(hid_t mem_type, void* buffer)>;

Handle string_type(std::size_t size, H5T_cset_t cset = H5T_CSET_UTF8) {
  Handle type = own(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy(H5T_C_S1)");
  check(H5Tset_size(type.get(), size), "H5Tset_size");
  check(H5Tset_cset(type.get(), cset), "H5Tset_cset");
  return type;
}

/// Reads one fixed-length string value whose file type is `file_type`. The memory type takes
/// the file's character set (the bytes are the same). A variable-length string is refused: its
/// bytes live in the file's global heap, which has no checksum, and HDF5 1.10 reads a damaged
/// heap entry with a crash instead of an error (seen with byte-mutated packings).
std::string read_string_value(hid_t file_type, const ReadFn& read, std::string_view what) {
  const H5T_cset_t cset = H5Tget_cset(file_type);
  if (cset < 0) check(-1, what);
  const htri_t variable = H5Tis_variable_str(file_type);
  if (variable < 0) check(-1, what);
  if (variable > 0)
    throw Hdf5Error(fmt::format(
        "{}: a variable-length string, which pore2field does not read (a damaged one can "
        "crash the HDF5 library; pore2field writes fixed-length strings since 2026-12; "
        "scripts/upgrade_h5.py rewrites an older file)",
        what));
  const std::size_t size = H5Tget_size(file_type);
  if (size == 0 || size > kMaxStringBytes)
    throw Hdf5Error(fmt::format("{}: a string of {} bytes (at most {} are read)", what, size,
                                kMaxStringBytes));
  Handle mem = string_type(size, cset);
  check(H5Tset_strpad(mem.get(), H5T_STR_NULLPAD), "H5Tset_strpad");
  std::string buffer(size, '\0');
  check(read(mem.get(), buffer.data()), what);
  buffer.resize(strnlen(buffer.data(), size));
  return buffer;
}

/// A fixed-length UTF-8 string type holding `value` exactly (HDF5 needs at least one byte).
Handle fixed_string_type(std::string_view value) {
  Handle type = string_type(std::max<std::size_t>(value.size(), 1));
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "H5Tset_strpad");
  return type;
}

/// The path of an open object ("/spheres/radius"), or "?" when HDF5 cannot tell.
std::string object_name(hid_t obj) {
  const ssize_t len = H5Iget_name(obj, nullptr, 0);
  if (len <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return "?";
  }
  std::string name(static_cast<std::size_t>(len) + 1, '\0');
  H5Iget_name(obj, name.data(), name.size());
  name.resize(static_cast<std::size_t>(len));
  return name;
}

/// Number of elements of a dataspace, or -1 on failure.
hssize_t n_points(hid_t space) { return H5Sget_simple_extent_npoints(space); }

/// Dataset creation properties: a non-empty array is stored in chunks with the Fletcher-32
/// checksum filter, so a damaged byte of its data is an error on read, not a wrong number.
/// Chunks hold whole rows and at most about 4 MiB.
Handle checksummed_layout(const Shape& shape, std::size_t element_bytes) {
  Handle dcpl = own(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate(dataset create)");
  hsize_t n = 1;
  for (hsize_t d : shape) n *= d;
  if (shape.empty() || n == 0) return dcpl;
  Shape chunk = shape;
  const hsize_t row = n / shape[0];
  const hsize_t max_rows = std::max<hsize_t>(1, (hsize_t{4} << 20) / (row * element_bytes));
  chunk[0] = std::min(shape[0], max_rows);
  check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk");
  check(H5Pset_fletcher32(dcpl.get()), "H5Pset_fletcher32");
  return dcpl;
}

void write_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                   const void* data, const Shape& shape, std::string_view units) {
  Handle space = shape.empty()
                     ? own(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate")
                     : own(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
                           H5Sclose, fmt::format("dataspace {} of '{}'", shape_str(shape), name));
  Handle dcpl = checksummed_layout(shape, H5Tget_size(file_type));
  Handle dataset = own(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                  dcpl.get(), H5P_DEFAULT),
                       H5Dclose, fmt::format("cannot create dataset '{}'", name));
  if (n_points(space.get()) > 0)
    check(H5Dwrite(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          fmt::format("cannot write dataset '{}'", name));
  set_string_attribute(dataset.get(), "units", units);
}

/// Refuses to read `n` elements of `bytes_each` from `dataset` when the file cannot hold them
/// (a damaged shape declares more than the dataset stores) or this machine cannot (more than
/// its physical memory): the error names the size, before anything is allocated.
void check_readable_size(hid_t dataset, const std::string& name, std::uint64_t n,
                         std::size_t bytes_each) {
  const long double bytes = static_cast<long double>(n) * static_cast<long double>(bytes_each);
  const long double stored = static_cast<long double>(H5Dget_storage_size(dataset));
  // A checksummed chunk stores 4 bytes more than its data; a dataset HDF5 compresses (none that
  // pore2field writes) could store less, so the rule applies to unfiltered and Fletcher-32 ones.
  Handle dcpl = own(H5Dget_create_plist(dataset), H5Pclose, "H5Dget_create_plist");
  const int n_filters = H5Pget_nfilters(dcpl.get());
  bool compressed = false;
  for (int i = 0; i < n_filters; ++i) {
    unsigned flags = 0;
    std::size_t n_values = 0;
    const H5Z_filter_t f = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags,
                                          &n_values, nullptr, 0, nullptr, nullptr);
    if (f != H5Z_FILTER_FLETCHER32) compressed = true;
  }
  if (!compressed && bytes > stored)
    throw Hdf5Error(fmt::format("dataset '{}' declares {} elements ({:.0Lf} bytes) but the file "
                                "stores {:.0Lf} bytes of it (a damaged file)",
                                name, n, bytes, stored));
  try {
    check_fits_in_memory(fmt::format("dataset '{}'", name), n, bytes_each);
  } catch (const InputError& e) {
    throw Hdf5Error(e.what());  // the reader adds the file's name (reading_user_file)
  }
}

template <class T>
std::vector<T> read_numbers(hid_t loc, const std::string& name, hid_t mem_type) {
  Handle dataset = open_dataset(loc, name);
  Handle space = own(H5Dget_space(dataset.get()), H5Sclose, "H5Dget_space");
  const hssize_t n = n_points(space.get());
  if (n < 0) check(-1, fmt::format("cannot read the shape of '{}'", name));
  check_readable_size(dataset.get(), name, static_cast<std::uint64_t>(n), sizeof(T));
  std::vector<T> values(static_cast<std::size_t>(n));
  if (n > 0)
    check(H5Dread(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          fmt::format("cannot read dataset '{}'", name));
  return values;
}

/// Opens the attribute `name` of `obj` when it exists and holds exactly one element.
Handle open_scalar_attribute(hid_t obj, const std::string& name, Handle& type) {
  const htri_t exists = H5Aexists(obj, name.c_str());
  if (exists < 0) check(-1, fmt::format("cannot look up attribute '{}' of '{}'", name, object_name(obj)));
  if (exists == 0) return {};
  Handle attr = own(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose,
                    fmt::format("cannot open attribute '{}'", name));
  Handle space = own(H5Aget_space(attr.get()), H5Sclose, "H5Aget_space");
  if (n_points(space.get()) != 1) return {};
  type = own(H5Aget_type(attr.get()), H5Tclose, "H5Aget_type");
  return attr;
}

template <class T>
void set_numeric_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type,
                           T value) {
  Handle space = own(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  Handle attr = own(H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT),
                    H5Aclose, fmt::format("cannot create attribute '{}'", name));
  check(H5Awrite(attr.get(), mem_type, &value), fmt::format("cannot write attribute '{}'", name));
}

}  // namespace

hsize_t DatasetInfo::n_elements() const {
  hsize_t n = 1;
  for (hsize_t d : shape) n *= d;
  return n;
}

std::string shape_str(const Shape& shape) {
  if (shape.empty()) return "scalar";
  return fmt::format("({})", fmt::join(shape, ", "));
}

DatasetInfo dataset_info(hid_t loc, const std::string& name) {
  Handle dataset = open_dataset(loc, name);
  Handle space = own(H5Dget_space(dataset.get()), H5Sclose, "H5Dget_space");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) check(-1, fmt::format("cannot read the shape of '{}'", name));
  DatasetInfo info;
  info.shape.resize(static_cast<std::size_t>(rank));
  if (rank > 0) check(H5Sget_simple_extent_dims(space.get(), info.shape.data(), nullptr),
                      "H5Sget_simple_extent_dims");
  Handle type = own(H5Dget_type(dataset.get()), H5Tclose, "H5Dget_type");
  info.type_class = H5Tget_class(type.get());
  info.type_size = H5Tget_size(type.get());
  info.units = string_attribute(dataset.get(), "units").value_or("");
  return info;
}

void write_doubles(hid_t loc, const std::string& name, const double* data, const Shape& shape,
                   std::string_view units) {
  write_dataset(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, shape, units);
}

void write_int64s(hid_t loc, const std::string& name, const std::int64_t* data,
                  const Shape& shape, std::string_view units) {
  write_dataset(loc, name, H5T_STD_I64LE, H5T_NATIVE_INT64, data, shape, units);
}

void write_string_dataset(hid_t loc, const std::string& name, std::string_view value) {
  Handle type = fixed_string_type(value);
  Handle space = own(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  Handle dataset = own(H5Dcreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                                  H5P_DEFAULT, H5P_DEFAULT),
                       H5Dclose, fmt::format("cannot create dataset '{}'", name));
  std::string bytes(value);
  bytes.resize(std::max<std::size_t>(bytes.size(), 1), '\0');
  check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()),
        fmt::format("cannot write dataset '{}'", name));
}

std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_numbers<double>(loc, name, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> read_int64s(hid_t loc, const std::string& name) {
  return read_numbers<std::int64_t>(loc, name, H5T_NATIVE_INT64);
}

std::string read_string_dataset(hid_t loc, const std::string& name) {
  Handle dataset = open_dataset(loc, name);
  Handle space = own(H5Dget_space(dataset.get()), H5Sclose, "H5Dget_space");
  Handle type = own(H5Dget_type(dataset.get()), H5Tclose, "H5Dget_type");
  if (n_points(space.get()) != 1 || H5Tget_class(type.get()) != H5T_STRING)
    throw Hdf5Error(fmt::format("dataset '{}' is not a single string", name));
  const hid_t id = dataset.get();
  return read_string_value(
      type.get(),
      [id](hid_t mem, void* buffer) { return H5Dread(id, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer); },
      fmt::format("cannot read dataset '{}'", name));
}

void set_string_attribute(hid_t obj, const std::string& name, std::string_view value) {
  Handle type = fixed_string_type(value);
  Handle space = own(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  Handle attr = own(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                               H5P_DEFAULT),
                    H5Aclose, fmt::format("cannot create attribute '{}'", name));
  std::string bytes(value);
  bytes.resize(std::max<std::size_t>(bytes.size(), 1), '\0');
  check(H5Awrite(attr.get(), type.get(), bytes.data()),
        fmt::format("cannot write attribute '{}'", name));
}

void set_double_attribute(hid_t obj, const std::string& name, double value) {
  set_numeric_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value);
}

void set_int_attribute(hid_t obj, const std::string& name, std::int64_t value) {
  set_numeric_attribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, value);
}

std::optional<std::string> string_attribute(hid_t obj, const std::string& name) {
  Handle type;
  Handle attr = open_scalar_attribute(obj, name, type);
  if (!attr || H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
  const hid_t id = attr.get();
  return read_string_value(
      type.get(), [id](hid_t mem, void* buffer) { return H5Aread(id, mem, buffer); },
      fmt::format("cannot read attribute '{}' of '{}'", name, object_name(obj)));
}

std::optional<double> double_attribute(hid_t obj, const std::string& name) {
  Handle type;
  Handle attr = open_scalar_attribute(obj, name, type);
  if (!attr) return std::nullopt;
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return std::nullopt;
  double value = 0.0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value),
        fmt::format("cannot read attribute '{}'", name));
  return value;
}

std::optional<std::int64_t> int_attribute(hid_t obj, const std::string& name) {
  Handle type;
  Handle attr = open_scalar_attribute(obj, name, type);
  if (!attr || H5Tget_class(type.get()) != H5T_INTEGER) return std::nullopt;
  std::int64_t value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_INT64, &value),
        fmt::format("cannot read attribute '{}'", name));
  return value;
}

bool is_link_name(std::string_view name) {
  return !name.empty() && name != "." && name.find('/') == std::string_view::npos;
}

std::vector<Child> children(hid_t group) {
  H5G_info_t info{};
  check(H5Gget_info(group, &info), "H5Gget_info");
  std::vector<Child> out;
  out.reserve(info.nlinks);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0,
                                           H5P_DEFAULT);
    if (len < 0) check(-1, "H5Lget_name_by_idx");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                           H5P_DEFAULT) < 0)
      check(-1, "H5Lget_name_by_idx");
    name.resize(static_cast<std::size_t>(len));
    const ObjectKind kind = object_kind(group, name);
    out.push_back({std::move(name), kind});
  }
  return out;
}

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < 3; ++d) flat[3 * i + static_cast<std::size_t>(d)] = v[i][d];
  return flat;
}

std::vector<Vec3> unflatten(const std::vector<double>& flat) {
  assert(flat.size() % 3 == 0);
  std::vector<Vec3> v(flat.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}

}  // namespace p2f::io::detail
