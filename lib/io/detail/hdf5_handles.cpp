#include "io/detail/hdf5_handles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

namespace p2f::io::detail {

namespace {

/// The most links or attributes an object header can list (HDF5 stores the count in 16 bits).
constexpr unsigned kMaxCompact = 65535;

/// Collects the description of each entry of the error stack (H5Ewalk2 callback).
herr_t collect_error(unsigned /*n*/, const H5E_error2_t* err, void* client) {
  auto& parts = *static_cast<std::vector<std::string>*>(client);
  std::string desc = err->desc ? err->desc : "";
  if (desc.empty()) {
    std::array<char, 256> minor{};
    if (H5Eget_msg(err->min_num, nullptr, minor.data(), minor.size()) > 0) desc = minor.data();
  }
  if (!desc.empty() && (parts.empty() || parts.back() != desc)) parts.push_back(std::move(desc));
  return 0;
}

/// Keeps a group's links and an object's attributes in its object header, however many there
/// are: the header is checksummed, while the "dense" storage HDF5 switches to past 8 entries
/// keeps the names in a fractal heap without checksums (a damaged name there crashed HDF5 1.10
/// while listing a group). `plist` is a group or file creation property list.
void keep_links_and_attributes_compact(hid_t plist) {
  check(H5Pset_link_phase_change(plist, kMaxCompact, kMaxCompact - 1), "H5Pset_link_phase_change");
  check(H5Pset_attr_phase_change(plist, kMaxCompact, kMaxCompact - 1), "H5Pset_attr_phase_change");
}

}  // namespace

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_); }

std::string take_error_stack() {
  std::vector<std::string> parts;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &parts);
  H5Eclear2(H5E_DEFAULT);
  // A system call's failure (a full disk, a file-size limit, an I/O error) is buried deep in the
  // stack as "errno = 28, error message = 'No space left on device'": say that first, with the
  // top of the stack, instead of the dozens of lines below it.
  for (const std::string& p : parts) {
    // A checksum that fails (the data's Fletcher-32, or the metadata's) means a damaged file.
    if (p.find("Fletcher32 checksum") != std::string::npos ||
        p.find("incorrect metadata checksum") != std::string::npos)
      return fmt::format("a checksum does not match: the file is damaged ({})", p);
    const std::size_t e = p.find("errno = ");
    const std::size_t m = p.find("error message = '", e == std::string::npos ? 0 : e);
    if (e == std::string::npos || m == std::string::npos) continue;
    const std::size_t from = m + 17, to = p.find('\'', from);
    const std::string number = p.substr(e + 8, p.find(',', e) - (e + 8));
    return fmt::format("{} (errno {}); {}", p.substr(from, to == std::string::npos ? std::string::npos : to - from),
                       number, parts.front());
  }
  return fmt::format("{}", fmt::join(parts, "; "));
}

void check(herr_t status, std::string_view what) {
  if (status >= 0) return;
  const std::string stack = take_error_stack();
  throw Hdf5Error(stack.empty() ? std::string(what) : fmt::format("{}: {}", what, stack));
}

Handle::Handle(Handle&& other) noexcept
    : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
    closer_ = other.closer_;
  }
  return *this;
}

void Handle::reset() noexcept {
  if (id_ >= 0 && closer_) {
    QuietErrors quiet;
    closer_(id_);
    H5Eclear2(H5E_DEFAULT);
  }
  id_ = H5I_INVALID_HID;
}

void Handle::close() {
  if (id_ < 0) return;
  const hid_t id = std::exchange(id_, H5I_INVALID_HID);
  check(closer_(id), "closing an HDF5 object");
}

Handle own(hid_t id, Handle::Closer closer, std::string_view what) {
  if (id < 0) check(-1, what);
  return Handle(id, closer);
}

Handle create_file(const std::string& path) {
  Handle fapl = own(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate(file access)");
  check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "H5Pset_fclose_degree");
  // The HDF5 1.10 file format: its superblock, object headers, B-trees and heaps carry
  // checksums, so a damaged file is an error on open or read (the 1.8 default format has none).
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110),
        "H5Pset_libver_bounds");
  Handle fcpl = own(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "H5Pcreate(file create)");
  keep_links_and_attributes_compact(fcpl.get());
  return own(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose,
             fmt::format("cannot create HDF5 file '{}'", path));
}

Handle open_file_read_only(const std::string& path) {
  return own(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
             fmt::format("cannot open HDF5 file '{}'", path));
}

Handle create_group(hid_t loc, const std::string& name) {
  Handle gcpl = own(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "H5Pcreate(group create)");
  keep_links_and_attributes_compact(gcpl.get());
  return own(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
             fmt::format("cannot create group '{}'", name));
}

Handle open_group(hid_t loc, const std::string& name) {
  return own(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose,
             fmt::format("cannot open group '{}'", name));
}

Handle open_dataset(hid_t loc, const std::string& name) {
  return own(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose,
             fmt::format("cannot open dataset '{}'", name));
}

ObjectKind object_kind(hid_t loc, const std::string& path) {
  std::string prefix;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    if (end > start) {
      if (!prefix.empty() || (start > 0 && path[0] == '/')) prefix += '/';
      prefix.append(path, start, end - start);
      const htri_t exists = H5Lexists(loc, prefix.c_str(), H5P_DEFAULT);
      // A failure (not a "no") is a damaged group: say so, rather than call the link missing.
      if (exists < 0) check(-1, fmt::format("cannot look up '{}'", prefix));
      if (exists == 0) return ObjectKind::none;
    }
    start = end + 1;
  }
  if (prefix.empty()) prefix = path.empty() ? "." : path;  // the root or loc itself
  const hid_t obj = H5Oopen(loc, prefix.c_str(), H5P_DEFAULT);
  if (obj < 0) check(-1, fmt::format("cannot open '{}'", prefix));
  const H5I_type_t type = H5Iget_type(obj);
  H5Oclose(obj);
  if (type == H5I_GROUP) return ObjectKind::group;
  if (type == H5I_DATASET) return ObjectKind::dataset;
  return ObjectKind::other;
}

}  // namespace p2f::io::detail
