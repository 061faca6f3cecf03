#include "io/detail/xdmf.hpp"

#include "io/detail/file_format.hpp"
#include "io/detail/hdf5_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <utility>

namespace p2f::io::detail {

namespace {

using Attributes = std::vector<std::pair<std::string_view, std::string>>;

/// Escapes the five XML special characters.
std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

/// A minimal indenting XML writer: every open() is matched by close().
class XmlWriter {
 public:
  XmlWriter() { out_ = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"; }
  void open(std::string_view tag, const Attributes& attributes) {
    start(tag, attributes);
    out_ += ">\n";
    stack_.emplace_back(tag);
  }
  void empty(std::string_view tag, const Attributes& attributes) {
    start(tag, attributes);
    out_ += "/>\n";
  }
  void leaf(std::string_view tag, const Attributes& attributes, std::string_view text) {
    start(tag, attributes);
    out_ += fmt::format(">{}</{}>\n", escape(text), tag);
  }
  void close() {
    const std::string tag = std::move(stack_.back());
    stack_.pop_back();
    out_ += fmt::format("{:{}}</{}>\n", "", 2 * stack_.size(), tag);
  }
  std::string str() && { return std::move(out_); }

 private:
  void start(std::string_view tag, const Attributes& attributes) {
    out_ += fmt::format("{:{}}<{}", "", 2 * stack_.size(), tag);
    for (const auto& [key, value] : attributes) out_ += fmt::format(" {}=\"{}\"", key, escape(value));
  }
  std::string out_;
  std::vector<std::string> stack_;
};

/// The document being built and the file it describes.
struct Context {
  hid_t file;
  const std::string& reference;  ///< HDF5 file as seen from the XDMF file.
  XmlWriter xml;
};

bool is_numeric(const DatasetInfo& info) {
  return info.type_class == H5T_FLOAT || info.type_class == H5T_INTEGER;
}

void data_item(Context& c, const std::string& path, const DatasetInfo& info) {
  c.xml.leaf("DataItem",
             {{"Dimensions", fmt::format("{}", fmt::join(info.shape, " "))},
              {"NumberType", info.type_class == H5T_INTEGER ? "Int" : "Float"},
              {"Precision", std::to_string(info.type_size)},
              {"Format", "HDF"}},
             c.reference + ":" + path);
}

/// Info of a numeric dataset at `path`, or nullopt.
std::optional<DatasetInfo> numeric_dataset(hid_t file, const std::string& path) {
  if (object_kind(file, path) != ObjectKind::dataset) return std::nullopt;
  DatasetInfo info = dataset_info(file, path);
  if (!is_numeric(info)) return std::nullopt;
  return info;
}

/// Attributes for every numeric dataset of `group` (except `skip`) with n rows, of shape (n)
/// (Scalar) or (n, 3) (Vector).
void attributes(Context& c, const std::string& group, hsize_t n, std::string_view center,
                const std::vector<std::string_view>& skip) {
  Handle g = open_group(c.file, group);
  for (const Child& child : children(g.get())) {
    if (child.kind != ObjectKind::dataset ||
        std::find(skip.begin(), skip.end(), child.name) != skip.end())
      continue;
    const std::string path = group + "/" + child.name;
    const DatasetInfo info = dataset_info(c.file, path);
    if (!is_numeric(info) || info.shape.empty() || info.shape[0] != n) continue;
    const bool scalar = info.shape.size() == 1;
    const bool vector = info.shape.size() == 2 && info.shape[1] == 3;
    if (!scalar && !vector) continue;
    c.xml.open("Attribute", {{"Name", child.name},
                             {"AttributeType", scalar ? "Scalar" : "Vector"},
                             {"Center", std::string(center)}});
    data_item(c, path, info);
    c.xml.close();
  }
}

/// Points with an (n, 3) float dataset `group/points_name`: their count, or 0.
hsize_t point_count(Context& c, const std::string& path) {
  const auto info = numeric_dataset(c.file, path);
  if (!info || info->type_class != H5T_FLOAT || info->shape.size() != 2 || info->shape[1] != 3)
    return 0;
  return info->shape[0];
}

void geometry(Context& c, const std::string& path) {
  c.xml.open("Geometry", {{"GeometryType", "XYZ"}});
  data_item(c, path, dataset_info(c.file, path));
  c.xml.close();
}

/// A Polyvertex grid of the spheres in `group` (position, and every per-sphere dataset).
void spheres_grid(Context& c, const std::string& group, const std::string& name) {
  const hsize_t n = point_count(c, group + "/position");
  if (n == 0) return;
  c.xml.open("Grid", {{"Name", name}, {"GridType", "Uniform"}});
  const Attributes topology{{"TopologyType", "Polyvertex"},
                            {"NumberOfElements", std::to_string(n)},
                            {"NodesPerElement", "1"}};
  const std::string cells = polyvertex_dataset(static_cast<std::size_t>(n));
  const auto cells_info = numeric_dataset(c.file, cells);
  if (cells_info && cells_info->type_class == H5T_INTEGER && cells_info->shape == Shape{n}) {
    c.xml.open("Topology", topology);
    data_item(c, cells, *cells_info);
    c.xml.close();
  } else {
    c.xml.empty("Topology", topology);
  }
  geometry(c, group + "/position");
  attributes(c, group, n, "Node", {"position"});
  c.xml.close();
}

/// A grid of `topology` elements (Tetrahedron: 4 nodes, Polyline: 2) in `group`: its points,
/// its connectivity dataset `connectivity` and every per-element dataset.
void element_grid(Context& c, const std::string& group, const std::string& name, const std::string& topology,
                  const std::string& connectivity, hsize_t nodes_per_element) {
  const hsize_t n_points = point_count(c, group + "/points");
  const auto cells = numeric_dataset(c.file, group + "/" + connectivity);
  if (n_points == 0 || !cells || cells->type_class != H5T_INTEGER || cells->shape.size() != 2 ||
      cells->shape[1] != nodes_per_element || cells->shape[0] == 0)
    return;
  c.xml.open("Grid", {{"Name", name}, {"GridType", "Uniform"}});
  Attributes topo{{"TopologyType", topology},
                                                        {"NumberOfElements", std::to_string(cells->shape[0])}};
  if (topology == "Polyline") topo.emplace_back("NodesPerElement", std::to_string(nodes_per_element));
  c.xml.open("Topology", topo);
  data_item(c, group + "/" + connectivity, *cells);
  c.xml.close();
  geometry(c, group + "/points");
  attributes(c, group, cells->shape[0], "Cell", {"points", connectivity});
  c.xml.close();
}

void frames_collection(Context& c) {
  c.xml.open("Grid", {{"Name", "frames"}, {"GridType", "Collection"},
                      {"CollectionType", "Temporal"}});
  for (const std::string& frame : frame_groups(c.file)) {
    std::optional<double> time;
    {
      Handle g = open_group(c.file, frame);
      time = double_attribute(g.get(), "time");
    }
    if (!time) continue;
    const std::string label = "frame_" + frame.substr(frame.rfind('/') + 1);
    c.xml.open("Grid", {{"Name", label}, {"GridType", "Collection"},
                        {"CollectionType", "Spatial"}});
    c.xml.empty("Time", {{"Value", fmt::format("{}", *time)}});  // shortest exact form
    if (object_kind(c.file, frame + "/particles") == ObjectKind::group)
      spheres_grid(c, frame + "/particles", "spheres");
    if (object_kind(c.file, frame + "/pores") == ObjectKind::group)
      element_grid(c, frame + "/pores", "pores", "Tetrahedron", "cells", 4);
    if (object_kind(c.file, frame + "/throats") == ObjectKind::group)
      element_grid(c, frame + "/throats", "throats", "Polyline", "segments", 2);
    c.xml.close();
  }
  c.xml.close();
}

}  // namespace

std::string companion_xdmf_path(const std::string& h5_path) {
  std::filesystem::path p(h5_path);
  if (p.extension() == ".xdmf")
    throw input_error({}, "", h5_path,
                      "an HDF5 file must not be named *.xdmf (its XDMF companion would replace it)");
  return p.replace_extension(".xdmf").string();
}

std::string relative_reference(const std::string& h5_path, const std::string& xdmf_path) {
  namespace fs = std::filesystem;
  const fs::path h5 = fs::absolute(h5_path).lexically_normal();
  const fs::path dir = fs::absolute(xdmf_path).parent_path().lexically_normal();
  const fs::path rel = h5.lexically_relative(dir);
  return rel.empty() ? h5.string() : rel.string();
}

std::string polyvertex_dataset(std::size_t n) { return fmt::format("/xdmf/polyvertex_{}", n); }

void ensure_polyvertex(hid_t file, std::size_t n) {
  if (n == 0 || object_kind(file, polyvertex_dataset(n)) == ObjectKind::dataset) return;
  if (object_kind(file, "/xdmf") != ObjectKind::group) create_group(file, "/xdmf");
  std::vector<std::int64_t> cells(n);
  std::iota(cells.begin(), cells.end(), std::int64_t{0});
  write_int64s(file, polyvertex_dataset(n), cells.data(), {n}, "1");
}

std::vector<std::string> frame_groups(hid_t file) {
  std::vector<std::pair<unsigned long long, std::string>> frames;
  if (object_kind(file, "/frames") != ObjectKind::group) return {};
  Handle g = open_group(file, "/frames");
  for (const Child& child : children(g.get())) {
    const bool digits = !child.name.empty() && child.name.size() < 19 &&
                        std::all_of(child.name.begin(), child.name.end(),
                                    [](char ch) { return ch >= '0' && ch <= '9'; });
    if (child.kind == ObjectKind::group && digits)
      frames.emplace_back(std::stoull(child.name), "/frames/" + child.name);
  }
  std::sort(frames.begin(), frames.end());
  std::vector<std::string> out;
  out.reserve(frames.size());
  for (auto& f : frames) out.push_back(std::move(f.second));
  return out;
}

std::string xdmf_document(hid_t file, std::string_view format, const std::string& h5_reference) {
  if (format != packing_format && format != results_format)
    throw InputError(fmt::format("no XDMF view is defined for '{}' files", format));
  Context c{file, h5_reference, {}};
  c.xml.open("Xdmf", {{"xmlns:xi", "http://www.w3.org/2001/XInclude"}, {"Version", "3.0"}});
  c.xml.open("Domain", {});
  if (format == packing_format)
    spheres_grid(c, "/spheres", "spheres");
  else
    frames_collection(c);
  c.xml.close();
  c.xml.close();
  return std::move(c.xml).str();
}

}  // namespace p2f::io::detail
