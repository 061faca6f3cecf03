#pragma once
/// \file RAII ownership of HDF5 identifiers, and HDF5 failures turned into exceptions.
///
/// Private to lib/io. Every function that calls HDF5 creates a QuietErrors guard first, so that
/// HDF5 never prints its error stack to stderr; a failed call becomes an Hdf5Error whose message
/// holds what was attempted and HDF5's own description (the error stack, innermost last).
/// The functions below expect such a guard to be alive in the caller.

#include "core/error.hpp"

#include <hdf5.h>

#include <string>
#include <string_view>

namespace p2f::io::detail {

/// An HDF5 call failed. A RunError: readers of user files catch it and rethrow it as an
/// InputError naming the file.
class Hdf5Error : public RunError {
 public:
  using RunError::RunError;
};

/// Switches off HDF5's automatic error printing (H5Eset_auto2) while alive and restores the
/// previous handler on destruction. HDF5 keeps this setting per thread inside the library; the
/// guard saves and restores it, so nesting is harmless and nothing stays changed.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t old_func_ = nullptr;
  void* old_data_ = nullptr;
};

/// The current HDF5 error stack as one line ("desc; desc; ..."), then clears it. Empty when
/// the stack is empty.
std::string take_error_stack();

/// Throws Hdf5Error "`what`: <HDF5 error stack>" when `status` < 0.
void check(herr_t status, std::string_view what);

/// Owns one HDF5 identifier (file, group, dataset, dataspace, datatype, attribute, property
/// list) and releases it with the matching close function. Move-only.
class Handle {
 public:
  /// H5Fclose, H5Gclose, H5Dclose, H5Sclose, H5Tclose, H5Aclose, H5Pclose, H5Oclose.
  using Closer = herr_t (*)(hid_t);

  Handle() = default;
  /// Takes ownership of `id`, which must be valid (>= 0).
  Handle(hid_t id, Closer closer) noexcept : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  /// The identifier (H5I_INVALID_HID when empty).
  hid_t get() const noexcept { return id_; }
  /// True when it owns an identifier.
  explicit operator bool() const noexcept { return id_ >= 0; }
  /// Closes now and reports a failure (Hdf5Error), e.g. a file whose cached data cannot be
  /// written. The destructor closes silently instead.
  void close();

 private:
  void reset() noexcept;

  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Wraps the result of an H5*open / H5*create call: Hdf5Error "`what`: ..." when `id` < 0.
Handle own(hid_t id, Handle::Closer closer, std::string_view what);

/// Creates (truncates) an HDF5 file for writing. Objects are closed with the file
/// (H5F_CLOSE_STRONG) so a closed file is really closed before it is renamed.
Handle create_file(const std::string& path);
/// Opens an existing HDF5 file read-only.
Handle open_file_read_only(const std::string& path);
/// Creates the group `name` under `loc`.
Handle create_group(hid_t loc, const std::string& name);
/// Opens the group `name` (a path relative to `loc`).
Handle open_group(hid_t loc, const std::string& name);
/// Opens the dataset `name` (a path relative to `loc`).
Handle open_dataset(hid_t loc, const std::string& name);

/// What a path names inside a file.
enum class ObjectKind { none, group, dataset, other };
/// Kind of the object at `path` relative to `loc` (every component checked, so a missing
/// intermediate group gives `none` instead of an error).
ObjectKind object_kind(hid_t loc, const std::string& path);

}  // namespace p2f::io::detail
