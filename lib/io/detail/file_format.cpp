#include "io/detail/file_format.hpp"

#include "io/detail/hdf5_data.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace p2f::io::detail {

namespace {

std::string kind_of(std::string_view format) {
  constexpr std::string_view prefix = "pore2field-";
  return std::string(format.starts_with(prefix) ? format.substr(prefix.size()) : format);
}

std::string class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integer";
    case H5T_FLOAT: return "floating-point";
    case H5T_STRING: return "string";
    default: return "non-numeric";
  }
}

}  // namespace

void write_header(hid_t file, std::string_view format, const FileMetadata& meta, std::int64_t version) {
  set_string_attribute(file, "format", format);
  set_int_attribute(file, "format_version", version);
  Handle group = create_group(file, "/metadata");
  set_string_attribute(group.get(), "kind", kind_of(format));
  set_string_attribute(group.get(), "version", meta.provenance.version);
  set_string_attribute(group.get(), "git_commit", meta.provenance.git_commit);
  set_string_attribute(group.get(), "command_line", meta.provenance.command_line);
  set_string_attribute(group.get(), "date", meta.provenance.date);
  set_string_attribute(group.get(), "host", meta.provenance.host);
  write_string_dataset(group.get(), "resolved_config", meta.resolved_config);
}

FileMetadata read_metadata(hid_t file) {
  FileMetadata meta;
  if (object_kind(file, "/metadata") != ObjectKind::group) return meta;
  Handle group = open_group(file, "/metadata");
  const hid_t g = group.get();
  meta.kind = string_attribute(g, "kind").value_or("");
  meta.provenance.version = string_attribute(g, "version").value_or("");
  meta.provenance.git_commit = string_attribute(g, "git_commit").value_or("");
  meta.provenance.command_line = string_attribute(g, "command_line").value_or("");
  meta.provenance.date = string_attribute(g, "date").value_or("");
  meta.provenance.host = string_attribute(g, "host").value_or("");
  if (object_kind(g, "resolved_config") == ObjectKind::dataset)
    meta.resolved_config = read_string_dataset(g, "resolved_config");
  return meta;
}

Handle open_user_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw input_error({}, "", path, "no such file");
  if (!fs::is_regular_file(status)) throw input_error({}, "", path, "not a regular file");
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(fmt::format("'{}' is not an HDF5 file", path));
  }
  return reading_user_file(path, [&] { return open_file_read_only(path); });
}

std::string pore2field_format(hid_t file, const std::string& path) {
  const std::optional<std::string> format = string_attribute(file, "format");
  if (!format)
    throw input_error({path}, "", "/",
                      "no 'format' attribute at the root: not a pore2field file");
  if (!format->starts_with("pore2field-"))
    throw input_error({path}, "/@format", *format, "not a pore2field file");
  const std::optional<std::int64_t> version = int_attribute(file, "format_version");
  if (!version)
    throw input_error({path}, "", "/", "no integer 'format_version' attribute at the root");
  if (*format == checkpoint_format) {
    if (*version != checkpoint_format_version)
      throw input_error({path}, "/@format_version", std::to_string(*version),
                        fmt::format("this pore2field reads checkpoints of version {} only: restart with the "
                                    "pore2field that wrote it",
                                    checkpoint_format_version));
  } else if (*version < 1 || *version > format_version) {
    throw input_error({path}, "/@format_version", std::to_string(*version),
                      fmt::format("this pore2field reads versions 1 to {}", format_version));
  }
  return *format;
}

DatasetInfo require_dataset(hid_t file, const std::string& path, const std::string& name,
                            H5T_class_t cls) {
  if (object_kind(file, name) != ObjectKind::dataset)
    throw input_error({path}, "", name, "missing dataset");
  DatasetInfo info = dataset_info(file, name);
  if (info.type_class != cls)
    throw input_error({path}, name, class_name(info.type_class) + " data",
                      fmt::format("must be {} {} dataset", cls == H5T_INTEGER ? "an" : "a",
                                  class_name(cls)));
  return info;
}

void require_shape(const std::string& path, const std::string& name, const DatasetInfo& info,
                   const Shape& expected, std::string_view reason) {
  if (info.shape != expected)
    throw input_error({path}, name, "shape " + shape_str(info.shape),
                      fmt::format("must have shape {}{}", shape_str(expected), reason));
}

}  // namespace p2f::io::detail
