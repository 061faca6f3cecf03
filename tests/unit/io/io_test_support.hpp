#pragma once
/// \file Helpers shared by the io tests: a fresh temporary folder, whole-file reading and
/// writing, direct HDF5 probes (the raw C API, independent of the code under test) and a small
/// XML reader for checking XDMF documents.

#include <catch2/catch.hpp>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace p2f::io::test {

namespace fs = std::filesystem;

/// A fresh folder under the system's temporary folder, removed with its contents at scope exit.
class TempDir {
 public:
  TempDir() {
    std::random_device entropy;
    path_ = fs::temp_directory_path() /
            ("p2f_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(entropy()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  /// `name` inside the folder, as a string.
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Names of the entries of the folder (not recursive), sorted.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(path_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path path_;
};

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const fs::path& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary);
  out << contents;
}

/// Bitwise equality of doubles (distinguishes -0 from 0, compares subnormals exactly).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// ---- HDF5 probes (raw C API) ------------------------------------------------

/// An HDF5 file opened for the duration of a probe.
class H5File {
 public:
  explicit H5File(const std::string& path, bool writable = false) {
    id_ = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id_ < 0) throw std::runtime_error("test: cannot open " + path);
  }
  ~H5File() { H5Fclose(id_); }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  hid_t id() const { return id_; }

  /// Dimensions of the dataset at `path`, nullopt when there is none.
  std::optional<std::vector<hsize_t>> shape(const std::string& path) const {
    if (!exists(path)) return std::nullopt;
    const hid_t ds = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    if (ds < 0) return std::nullopt;
    const hid_t space = H5Dget_space(ds);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Sclose(space);
    H5Dclose(ds);
    return dims;
  }
  /// True when every component of `path` exists.
  bool exists(const std::string& path) const {
    std::string prefix;
    std::stringstream parts(path);
    std::string part;
    while (std::getline(parts, part, '/')) {
      if (part.empty()) continue;
      prefix += "/" + part;
      if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
  }
  /// A scalar fixed-length string attribute of the object at `object` (what pore2field writes;
  /// nullopt for a variable-length one, so a layout test fails on it). Read in the attribute's
  /// own character set.
  std::optional<std::string> string_attribute(const std::string& object, const std::string& name) const {
    if (H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
    const hid_t attr = H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    const hid_t file_type = H5Aget_type(attr);
    std::optional<std::string> value;
    if (H5Tget_class(file_type) == H5T_STRING && H5Tis_variable_str(file_type) == 0) {
      const std::size_t size = H5Tget_size(file_type);
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, size);
      H5Tset_strpad(type, H5T_STR_NULLPAD);
      H5Tset_cset(type, H5Tget_cset(file_type));
      std::string text(size, '\0');
      if (H5Aread(attr, type, text.data()) >= 0) value = std::string(text.c_str());
      H5Tclose(type);
    }
    H5Tclose(file_type);
    H5Aclose(attr);
    return value;
  }
  /// True when the dataset at `path` is chunked with the Fletcher-32 checksum filter.
  bool checksummed(const std::string& path) const {
    const hid_t ds = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(ds);
    bool found = H5Pget_layout(dcpl) == H5D_CHUNKED &&
                 H5Pget_filter_by_id2(dcpl, H5Z_FILTER_FLETCHER32, nullptr, nullptr, nullptr, 0, nullptr, nullptr) >= 0;
    H5Eclear2(H5E_DEFAULT);
    H5Pclose(dcpl);
    H5Dclose(ds);
    return found;
  }
  /// True when the group at `path` keeps its links, and its attributes, in its (checksummed)
  /// object header rather than in HDF5's dense storage (a fractal heap without checksums).
  bool compact(const std::string& path) const {
    H5G_info_t info{};
    H5Gget_info_by_name(id_, path.c_str(), &info, H5P_DEFAULT);
    H5O_info_t oinfo{};
    H5Oget_info_by_name2(id_, path.c_str(), &oinfo, H5O_INFO_NUM_ATTRS, H5P_DEFAULT);
    const hid_t obj = H5Oopen(id_, path.c_str(), H5P_DEFAULT);
    const hid_t gcpl = H5Gget_create_plist(obj);
    unsigned max_compact = 0, min_dense = 0;
    H5Pget_attr_phase_change(gcpl, &max_compact, &min_dense);
    H5Pclose(gcpl);
    H5Oclose(obj);
    return info.storage_type == H5G_STORAGE_TYPE_COMPACT && oinfo.num_attrs <= max_compact;
  }
  /// The superblock version (2 and up carry checksums on all the file's metadata).
  unsigned superblock_version() const {
    H5F_info2_t info{};
    H5Fget_info2(id_, &info);
    return info.super.version;
  }
  /// A scalar numeric attribute read as double.
  std::optional<double> double_attribute(const std::string& object, const std::string& name) const {
    if (H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
    const hid_t attr = H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    double v = 0;
    const herr_t rc = H5Aread(attr, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(attr);
    return rc >= 0 ? std::optional<double>(v) : std::nullopt;
  }
  /// Overwrites the whole float64 dataset at `path` (same number of elements).
  void overwrite(const std::string& path, const std::vector<double>& values) {
    const hid_t ds = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    REQUIRE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    H5Dclose(ds);
  }
  void overwrite(const std::string& path, const std::vector<std::int64_t>& values) {
    const hid_t ds = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    REQUIRE(H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    H5Dclose(ds);
  }
  /// Replaces the dataset at `path` by a new float64 dataset of shape `dims`.
  void replace(const std::string& path, const std::vector<hsize_t>& dims, const std::vector<double>& values) {
    if (exists(path)) H5Ldelete(id_, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t ds = H5Dcreate2(id_, path.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(ds >= 0);
    if (!values.empty()) REQUIRE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    H5Dclose(ds);
    H5Sclose(space);
  }
  /// Replaces the dataset at `path` by a chunked dataset of shape `dims` whose chunks
  /// are never written (int64 when `integer`): it declares far more data than the file stores.
  void declare_unwritten(const std::string& path, const std::vector<hsize_t>& dims, bool integer = false) {
    if (exists(path)) H5Ldelete(id_, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    std::vector<hsize_t> chunk(dims.size(), 1);
    chunk[0] = 1024;
    H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    const hid_t ds = H5Dcreate2(id_, path.c_str(), integer ? H5T_STD_I64LE : H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    REQUIRE(ds >= 0);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
  }
  void remove(const std::string& path) { REQUIRE(H5Ldelete(id_, path.c_str(), H5P_DEFAULT) >= 0); }
  /// Replaces the string attribute `name` of `object` (fixed length, as pore2field writes; or
  /// variable length, as pore2field wrote before 2026-12 and h5py writes a Python str).
  void set_string_attribute(const std::string& object, const std::string& name, const std::string& value,
                            bool variable_length = false) {
    if (H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
      H5Adelete_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, variable_length ? H5T_VARIABLE : std::max<std::size_t>(value.size(), 1));
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate_by_name(id_, object.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char* text = value.c_str();
    std::string padded = value;
    padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
    REQUIRE(H5Awrite(attr, type, variable_length ? static_cast<const void*>(&text)
                                                 : static_cast<const void*>(padded.data())) >= 0);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
  }

 private:
  hid_t id_ = -1;
};

/// Creates an HDF5 file holding one small dataset and no pore2field attributes.
inline void write_foreign_hdf5(const std::string& path) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[1] = {2};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t ds = H5Dcreate2(file, "/data", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const double v[2] = {1, 2};
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  H5Dclose(ds);
  H5Sclose(space);
  H5Fclose(file);
}

// ---- XML --------------------------------------------------------------------

/// An XML element: tag, attributes, text content and children.
struct XmlElement {
  std::string tag;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<std::unique_ptr<XmlElement>> children;

  /// Every descendant (and itself) with the given tag, depth first.
  void collect(const std::string& name, std::vector<const XmlElement*>& out) const {
    if (tag == name) out.push_back(this);
    for (const auto& c : children) c->collect(name, out);
  }
  std::vector<const XmlElement*> all(const std::string& name) const {
    std::vector<const XmlElement*> out;
    collect(name, out);
    return out;
  }
  /// Direct children with the given tag.
  std::vector<const XmlElement*> kids(const std::string& name) const {
    std::vector<const XmlElement*> out;
    for (const auto& c : children)
      if (c->tag == name) out.push_back(c.get());
    return out;
  }
  std::string attr(const std::string& key) const {
    const auto it = attributes.find(key);
    return it == attributes.end() ? std::string() : it->second;
  }
};

/// Parses a small XML document (declarations, comments, elements, attributes in double quotes,
/// the five predefined entities). Throws std::runtime_error when it is not well formed, e.g. a
/// closing tag that does not match the open one or an element left open.
class XmlReader {
 public:
  static std::unique_ptr<XmlElement> parse(const std::string& text) {
    XmlReader r(text);
    return r.document();
  }

 private:
  explicit XmlReader(const std::string& text) : s_(text) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML: " + why + " at offset " + std::to_string(i_));
  }
  static std::string unescape(const std::string& in) {
    std::string out;
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (in[k] != '&') { out += in[k]; continue; }
      const std::size_t end = in.find(';', k);
      const std::string entity = in.substr(k + 1, end - k - 1);
      static const std::map<std::string, char> table{{"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      const auto it = table.find(entity);
      if (end == std::string::npos || it == table.end()) throw std::runtime_error("XML: bad entity");
      out += it->second;
      k = end;
    }
    return out;
  }
  void skip_space() { while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_; }
  std::string name() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == ':' || s_[i_] == '_' || s_[i_] == '-')) ++i_;
    if (i_ == start) fail("expected a name");
    return s_.substr(start, i_ - start);
  }
  void skip_misc() {
    for (;;) {
      skip_space();
      if (s_.compare(i_, 2, "<?") == 0) { i_ = s_.find("?>", i_); if (i_ == std::string::npos) fail("open <?"); i_ += 2; }
      else if (s_.compare(i_, 4, "<!--") == 0) { i_ = s_.find("-->", i_); if (i_ == std::string::npos) fail("open comment"); i_ += 3; }
      else return;
    }
  }
  std::unique_ptr<XmlElement> document() {
    skip_misc();
    auto root = element();
    skip_misc();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }
  std::unique_ptr<XmlElement> element() {
    if (i_ >= s_.size() || s_[i_] != '<') fail("expected '<'");
    ++i_;
    auto e = std::make_unique<XmlElement>();
    e->tag = name();
    for (;;) {
      skip_space();
      if (s_.compare(i_, 2, "/>") == 0) { i_ += 2; return e; }
      if (i_ < s_.size() && s_[i_] == '>') { ++i_; break; }
      const std::string key = name();
      skip_space();
      if (i_ >= s_.size() || s_[i_] != '=') fail("expected '='");
      ++i_;
      skip_space();
      if (i_ >= s_.size() || s_[i_] != '"') fail("expected '\"'");
      const std::size_t end = s_.find('"', i_ + 1);
      if (end == std::string::npos) fail("unterminated attribute");
      if (!e->attributes.emplace(key, unescape(s_.substr(i_ + 1, end - i_ - 1))).second) fail("duplicate attribute " + key);
      i_ = end + 1;
    }
    for (;;) {
      const std::size_t lt = s_.find('<', i_);
      if (lt == std::string::npos) fail("element <" + e->tag + "> is not closed");
      e->text += unescape(s_.substr(i_, lt - i_));
      i_ = lt;
      if (s_.compare(i_, 4, "<!--") == 0) { skip_misc(); continue; }
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        const std::string closing = name();
        if (closing != e->tag) fail("</" + closing + "> closes <" + e->tag + ">");
        skip_space();
        if (i_ >= s_.size() || s_[i_] != '>') fail("expected '>'");
        ++i_;
        return e;
      }
      e->children.push_back(element());
    }
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// Parses "a b c" into numbers.
inline std::vector<hsize_t> parse_dimensions(const std::string& text) {
  std::vector<hsize_t> dims;
  std::istringstream in(text);
  hsize_t d = 0;
  while (in >> d) dims.push_back(d);
  return dims;
}

/// Checks an XDMF file against the HDF5 file it references: well formed; every HDF DataItem
/// "file:/path" names an existing dataset of the stated Dimensions, in a file given relative
/// to the XDMF's folder; topologies state NumberOfElements equal to their connectivity rows;
/// geometries are (n, 3); node attributes have n rows and cell attributes one per element.
/// Returns the parsed document.
inline std::unique_ptr<XmlElement> check_xdmf(const fs::path& xdmf) {
  auto doc = XmlReader::parse(read_file(xdmf));
  REQUIRE(doc->tag == "Xdmf");
  REQUIRE(doc->attr("Version") == "3.0");
  for (const XmlElement* item : doc->all("DataItem")) {
    REQUIRE(item->attr("Format") == "HDF");
    const std::string ref = trim(item->text);
    const auto colon = ref.find(':');
    REQUIRE(colon != std::string::npos);
    const std::string h5 = ref.substr(0, colon), dataset = ref.substr(colon + 1);
    INFO(ref);
    REQUIRE(fs::path(h5).is_relative());
    H5File file((xdmf.parent_path() / h5).string());
    const auto shape = file.shape(dataset);
    REQUIRE(shape.has_value());
    CHECK(*shape == parse_dimensions(item->attr("Dimensions")));
  }
  for (const XmlElement* grid : doc->all("Grid")) {
    if (grid->attr("GridType") != "Uniform") continue;
    const auto topology = grid->kids("Topology");
    const auto geometry = grid->kids("Geometry");
    REQUIRE(topology.size() == 1);
    REQUIRE(geometry.size() == 1);
    const auto n_elements = static_cast<hsize_t>(std::stoull(topology[0]->attr("NumberOfElements")));
    const auto geo = parse_dimensions(geometry[0]->kids("DataItem").at(0)->attr("Dimensions"));
    REQUIRE(geo.size() == 2);
    CHECK(geo[1] == 3);
    const auto connectivity = topology[0]->kids("DataItem");
    if (!connectivity.empty())
      CHECK(parse_dimensions(connectivity[0]->attr("Dimensions")).at(0) == n_elements);
    if (topology[0]->attr("TopologyType") == "Polyvertex") CHECK(n_elements == geo[0]);
    for (const XmlElement* a : grid->kids("Attribute")) {
      const auto dims = parse_dimensions(a->kids("DataItem").at(0)->attr("Dimensions"));
      INFO(a->attr("Name"));
      CHECK(dims.at(0) == (a->attr("Center") == "Node" ? geo[0] : n_elements));
      CHECK((a->attr("AttributeType") == "Scalar" ? dims.size() == 1 : dims.size() == 2 && dims[1] == 3));
    }
  }
  return doc;
}

}  // namespace p2f::io::test
