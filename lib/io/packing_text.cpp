// Text packings: `x y z r` per line (the format Yade users exchange), parsed with
// std::from_chars so that reading is locale-independent and fast.
#include "io/packing_file.hpp"

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/detail/packing_arrays.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <charconv>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

namespace p2f::io {

namespace {

constexpr bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// 1-based column of the 0-based byte position `pos` (saturating for absurdly long lines).
int column_of(std::size_t pos) {
  return pos >= static_cast<std::size_t>(INT_MAX) ? INT_MAX : static_cast<int>(pos) + 1;
}

/// `text` for a message: at most 60 bytes, control characters as \xNN (a NUL would end
/// the message).
std::string shown(std::string_view text) {
  const bool cut = text.size() > 60;
  std::string out;
  for (char c : text.substr(0, cut ? 57 : text.size())) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  return cut ? out + "..." : out;
}

/// A word of a line and its 0-based byte position in the line.
struct Token {
  std::string_view text;
  std::size_t pos = 0;
};

/// The first words of a line (a word starting with '#' ends the line).
struct Tokens {
  std::array<Token, 7> items{};
  std::size_t count = 0;
  std::size_t end = 0;  ///< Position just after the last word read (where a missing one would be).
};

/// Splits `line` from position `from` on into at most `max` words.
Tokens tokenize(std::string_view line, std::size_t from, std::size_t max) {
  Tokens t;
  t.end = from;
  std::size_t i = from;
  while (t.count < max) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i == line.size() || line[i] == '#') break;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    t.items[t.count++] = {line.substr(start, i - start), start};
    t.end = i;
  }
  return t;
}

/// The text from the first word to the end of the last one.
std::string_view span_of(std::string_view line, const Tokens& t) {
  return t.count == 0 ? std::string_view{} : line.substr(t.items[0].pos, t.end - t.items[0].pos);
}

/// Parses the text of one packing file, line by line.
class TextParser {
 public:
  explicit TextParser(const std::string& name) : name_(name) { packing_.psd.kind = "imported"; }

  void parse_line(std::string_view line, int number);
  particles::Packing finish();

 private:
  SourceLocation at(std::size_t pos) const { return {name_, line_, column_of(pos)}; }
  double number(const Token& token, std::string_view key) const;
  void box_line(std::string_view line, std::size_t word);
  void sphere_line(std::string_view line);
  void format_line(std::string_view line, std::size_t word);
  void periodic_line(std::string_view line, std::size_t word);
  void shear_line(std::string_view line, std::size_t word);
  void check_centres_in_box() const;

  const std::string& name_;
  int line_ = 0;
  particles::Packing packing_;
  std::optional<Box> box_;
  int box_line_ = 0;
  std::vector<int> sphere_lines_;  ///< The line of each sphere, for errors found at the end.
  std::size_t first_column_ = 0;  ///< Column of x (1 after a `#format id_x_y_z_r...` line).
};

double TextParser::number(const Token& token, std::string_view key) const {
  std::string_view s = token.text;
  if (s.size() > 1 && s[0] == '+' && s[1] != '+' && s[1] != '-') s.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range)
    throw input_error(at(token.pos), key, shown(token.text), "out of the range of a double");
  if (ec != std::errc{} || end != s.data() + s.size())
    throw input_error(at(token.pos), key, shown(token.text), "must be a number");
  if (!std::isfinite(value))
    throw input_error(at(token.pos), key, shown(token.text), "must be finite");
  return value;
}

void TextParser::box_line(std::string_view line, std::size_t word) {
  static constexpr std::array<const char*, 6> keys{"box.xmin", "box.ymin", "box.zmin",
                                                   "box.xmax", "box.ymax", "box.zmax"};
  const Tokens t = tokenize(line, word + 3, 7);
  if (box_)
    throw input_error(at(word), "box", shown(span_of(line, t)),
                      fmt::format("given twice; first on line {}", box_line_));
  if (t.count != 6)
    throw input_error(at(t.count > 6 ? t.items[6].pos : t.end), "box", shown(span_of(line, t)),
                      fmt::format("a box line needs exactly 6 numbers xmin ymin zmin xmax ymax "
                                  "zmax, found {}", t.count > 6 ? "more" : std::to_string(t.count)));
  std::array<double, 6> v{};
  for (std::size_t k = 0; k < 6; ++k) v[k] = number(t.items[k], keys[k]);
  for (std::size_t d = 0; d < 3; ++d) {
    const Token& hi = t.items[d + 3];
    if (!(v[d] < v[d + 3]))
      throw input_error(at(hi.pos), keys[d + 3], shown(hi.text),
                        fmt::format("must be > {} = {}", keys[d], shown(t.items[d].text)));
    if (!std::isfinite(v[d + 3] - v[d]))
      throw input_error(at(hi.pos), keys[d + 3], shown(hi.text),
                        fmt::format("{} - {} must be finite", keys[d + 3], keys[d]));
  }
  box_ = Box{Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])};
  box_line_ = line_;
}

void TextParser::sphere_line(std::string_view line) {
  static constexpr std::array<const char*, 4> keys{"x", "y", "z", "r"};
  const std::size_t c0 = first_column_;
  const Tokens t = tokenize(line, 0, 4 + c0);
  if (t.count < 4 + c0)
    throw input_error(at(t.end), "", shown(span_of(line, t)),
                      fmt::format("a sphere line needs {} columns {}x y z r, found {}", 4 + c0, c0 ? "id " : "", t.count));
  std::array<double, 4> v{};
  for (std::size_t k = 0; k < 4; ++k) v[k] = number(t.items[k + c0], keys[k]);
  if (!(v[3] > 0)) throw input_error(at(t.items[3 + c0].pos), "r", shown(t.items[3 + c0].text), "must be > 0");
  packing_.spheres.add(Vec3(v[0], v[1], v[2]), v[3]);
  sphere_lines_.push_back(line_);
}

void TextParser::parse_line(std::string_view line, int number) {
  line_ = number;
  std::size_t i = 0;
  while (i < line.size() && is_blank(line[i])) ++i;
  if (i == line.size()) return;
  if (line[i] != '#') return sphere_line(line);
  ++i;
  while (i < line.size() && is_blank(line[i])) ++i;
  if (line.substr(i, 3) == "box" && (i + 3 == line.size() || is_blank(line[i + 3])))
    box_line(line, i);
  else if (line.substr(i, 6) == "format" && (i + 6 == line.size() || is_blank(line[i + 6])))
    format_line(line, i);
  else if (line.substr(i, 8) == "periodic" && (i + 8 == line.size() || is_blank(line[i + 8])))
    periodic_line(line, i);
  else if (line.substr(i, 5) == "shear" && (i + 5 == line.size() || is_blank(line[i + 5])))
    shear_line(line, i);
}

void TextParser::shear_line(std::string_view line, std::size_t word) {
  // `# shear x z 1.5e-4`: a sheared periodic cell, the image one period up z shifted by 1.5e-4 m
  // along x.
  const Tokens t = tokenize(line, word + 5, 4);
  if (t.count != 3)
    throw input_error(at(t.count > 3 ? t.items[3].pos : t.end), "shear", shown(span_of(line, t)),
                      "a shear line names the flow axis, the gradient axis and the offset [m], e.g. '# shear x z 1.5e-4'");
  int axis[2] = {-1, -1};
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string_view a = t.items[k].text;
    if (a != "x" && a != "y" && a != "z")
      throw input_error(at(t.items[k].pos), "shear", shown(a), "must be x, y or z");
    axis[k] = a[0] - 'x';
  }
  if (axis[0] == axis[1])
    throw input_error(at(t.items[1].pos), "shear", shown(t.items[1].text), "the gradient axis must differ from the flow axis");
  Real offset = 0.0;
  const std::string word_text(t.items[2].text);
  char* end = nullptr;
  offset = std::strtod(word_text.c_str(), &end);
  if (end != word_text.c_str() + word_text.size() || !std::isfinite(offset))
    throw input_error(at(t.items[2].pos), "shear", shown(t.items[2].text), "the offset must be a finite number [m]");
  packing_.shear_flow = axis[0];
  packing_.shear_gradient = axis[1];
  packing_.shear_offset = offset;
}

void TextParser::periodic_line(std::string_view line, std::size_t word) {
  // `# periodic x y z`: the axes along which the box is one period of the sample.
  const Tokens t = tokenize(line, word + 8, 4);
  if (t.count == 0 || t.count > 3)
    throw input_error(at(t.count > 3 ? t.items[3].pos : t.end), "periodic", shown(span_of(line, t)),
                      "a periodic line names 1 to 3 axes, e.g. '# periodic x y z'");
  for (std::size_t k = 0; k < t.count; ++k) {
    const std::string_view a = t.items[k].text;
    if (a != "x" && a != "y" && a != "z")
      throw input_error(at(t.items[k].pos), "periodic", shown(a), "must be x, y or z");
    packing_.periodic[static_cast<std::size_t>(a[0] - 'x')] = true;
  }
}

void TextParser::format_line(std::string_view line, std::size_t word) {
  // Yade's export.text / textExt header: `#format x_y_z_r`, `x_y_z_r_matId`, `x_y_z_r_attrs`
  // (extra columns after r) or `id_x_y_z_r_matId` (the body id first).
  const Tokens t = tokenize(line, word + 6, 2);
  const std::string_view name = t.count > 0 ? t.items[0].text : std::string_view{};
  if (!packing_.spheres.empty())
    throw input_error(at(word), "format", shown(name), "must come before the first sphere line");
  if (name.starts_with("x_y_z_r")) first_column_ = 0;
  else if (name.starts_with("id_x_y_z_r")) first_column_ = 1;
  else
    throw input_error(at(t.count > 0 ? t.items[0].pos : t.end), "format", shown(name),
                      "must be a Yade text format with x y z r: x_y_z_r, x_y_z_r_matId, x_y_z_r_attrs or "
                      "id_x_y_z_r_matId");
}

/// Every centre inside the given box along its walled axes (a periodic axis wraps centres), checked
/// once the whole file is read: the box and periodic lines may come after the spheres.
void TextParser::check_centres_in_box() const {
  static constexpr std::array<const char*, 3> keys{"x", "y", "z"};
  const auto& s = packing_.spheres;
  for (std::size_t i = 0; i < s.n(); ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      const double x = s.position[i][k];
      if (!packing_.periodic[k] && (x < box_->lo[k] || x > box_->hi[k]))
        throw input_error({name_, sphere_lines_[i]}, keys[k], fmt::format("{:.17g}", x),
                          fmt::format("a sphere's centre must lie in the box: {} in [{:.17g}, {:.17g}] (line {})",
                                      keys[k], box_->lo[k], box_->hi[k], box_line_));
    }
}

particles::Packing TextParser::finish() {
  if (packing_.shear_gradient >= 0 && !(packing_.periodic[static_cast<std::size_t>(packing_.shear_flow)] &&
                                        packing_.periodic[static_cast<std::size_t>(packing_.shear_gradient)]))
    throw input_error({name_}, "shear", fmt::format("{} {}", "xyz"[packing_.shear_flow], "xyz"[packing_.shear_gradient]),
                      "a sheared cell needs both axes periodic (a '# periodic' line naming them)");
  if (packing_.spheres.empty())
    throw input_error({name_}, "", "",
                      "contains no sphere (expected lines 'x y z r', '#' comments, an optional "
                      "'# box xmin ymin zmin xmax ymax zmax' line)");
  if (box_) {
    check_centres_in_box();
    packing_.box = *box_;
    return std::move(packing_);
  }
  const auto& s = packing_.spheres;
  Box bounds{s.position[0] - Vec3::Constant(s.radius[0]), s.position[0] + Vec3::Constant(s.radius[0])};
  for (std::size_t i = 1; i < s.n(); ++i) {
    bounds.lo = bounds.lo.cwiseMin(s.position[i] - Vec3::Constant(s.radius[i]));
    bounds.hi = bounds.hi.cwiseMax(s.position[i] + Vec3::Constant(s.radius[i]));
  }
  if (!bounds.is_valid() || !bounds.size().allFinite())
    throw input_error({name_}, "", "",
                      "the bounding box of the spheres is degenerate or not finite; add a "
                      "'# box xmin ymin zmin xmax ymax zmax' line");
  packing_.box = bounds;
  packing_.box_inferred = true;
  spdlog::warn("{}: no '# box xmin ymin zmin xmax ymax zmax' line: the box is the spheres' bounding box "
               "[{:.6g}, {:.6g}, {:.6g}] .. [{:.6g}, {:.6g}, {:.6g}] m, larger than the real one when the spheres "
               "overlap its walls (K comes out higher); give the real box in the file",
               name_, bounds.lo.x(), bounds.lo.y(), bounds.lo.z(), bounds.hi.x(), bounds.hi.y(), bounds.hi.z());
  return std::move(packing_);
}

/// Every word of `line` from position `from` on, up to `max` words, into `words` (cleared first).
void split_words(std::string_view line, std::size_t from, std::size_t max, std::vector<Token>& words) {
  words.clear();
  for (std::size_t i = from; words.size() < max;) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    words.push_back({line.substr(start, i - start), start});
  }
}

/// Parses a LAMMPS / LIGGGHTS text dump: `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`,
/// `ITEM: BOX BOUNDS` and `ITEM: ATOMS <columns>` sections, one snapshot after another.
class DumpParser {
 public:
  explicit DumpParser(const std::string& name) : name_(name) {}

  void parse_line(std::string_view line, int number);
  particles::Packing finish();

 private:
  enum class Expect { item, timestep, count, bounds, atoms };
  SourceLocation at(std::size_t pos) const { return {name_, line_, column_of(pos)}; }
  double number(const Token& token, std::string_view key) const;
  void item_line(std::string_view line, std::size_t pos);
  void atoms_header(std::string_view line, std::size_t from);
  void atom_line(std::string_view line);

  const std::string& name_;
  int line_ = 0;
  Expect expect_ = Expect::item;
  std::int64_t timestep_ = -1, count_ = -1, read_ = 0;
  int bound_ = 0;               ///< Box bound lines read (x, y, z).
  bool scaled_ = false;         ///< xs ys zs: positions as fractions of the box.
  bool diameter_ = false;       ///< A diameter column instead of radius.
  std::array<std::size_t, 4> column_{};  ///< Columns of x, y, z and the radius (or diameter).
  std::size_t n_columns_ = 0;
  std::int64_t snapshots_ = 0;
  particles::Packing packing_;
  std::vector<Token> words_;  ///< The words of the atom line being read.
};

double DumpParser::number(const Token& token, std::string_view key) const {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(token.text.data(), token.text.data() + token.text.size(), value);
  if (ec != std::errc{} || end != token.text.data() + token.text.size() || !std::isfinite(value))
    throw input_error(at(token.pos), key, shown(token.text), "must be a finite number");
  return value;
}

void DumpParser::item_line(std::string_view line, std::size_t pos) {
  std::string_view item = line.substr(pos + 5);
  while (!item.empty() && is_blank(item.front())) item.remove_prefix(1);
  pos = static_cast<std::size_t>(item.data() - line.data()) - 5;  // `pos + 5` is where the name starts
  auto is = [&](std::string_view name) { return item.starts_with(name); };
  if (is("TIMESTEP")) {
    expect_ = Expect::timestep;
    packing_ = particles::Packing{};
    packing_.psd.kind = "imported";
    count_ = -1;
    read_ = 0;
    bound_ = 0;
    ++snapshots_;
  } else if (is("NUMBER OF ATOMS")) {
    expect_ = Expect::count;
  } else if (is("BOX BOUNDS")) {
    const Tokens t = tokenize(line, pos + 5 + 10, 7);
    for (std::size_t k = 0; k < t.count; ++k)
      if (t.items[k].text == "xy" || t.items[k].text == "xz" || t.items[k].text == "yz")
        throw input_error(at(t.items[k].pos), "BOX BOUNDS", shown(span_of(line, t)),
                          "a triclinic (sheared) box: only orthogonal boxes are read");
    expect_ = Expect::bounds;
  } else if (is("ATOMS")) {
    atoms_header(line, pos + 5 + 5);
    expect_ = Expect::atoms;
  } else {
    throw input_error(at(pos + 5), "ITEM", shown(item), "must be TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS or ATOMS");
  }
}

void DumpParser::atoms_header(std::string_view line, std::size_t from) {
  while (from < line.size() && is_blank(line[from])) ++from;
  std::vector<Token> names;
  split_words(line, from, std::numeric_limits<std::size_t>::max(), names);
  auto find = [&](std::initializer_list<std::string_view> candidates, int& which) -> std::ptrdiff_t {
    which = 0;
    for (std::string_view c : candidates) {
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k].text == c) return static_cast<std::ptrdiff_t>(k);
      ++which;
    }
    return -1;
  };
  int kind = 0;
  const std::array<std::array<std::string_view, 3>, 3> positions{{{"x", "xu", "xs"}, {"y", "yu", "ys"}, {"z", "zu", "zs"}}};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::ptrdiff_t k = find({positions[a][0], positions[a][1], positions[a][2]}, kind);
    if (k < 0)
      throw input_error(at(from), "ATOMS", shown(line.substr(from)),
                        fmt::format("needs a column {0}, {0}u or {0}s", positions[a][0]));
    if (a == 0) scaled_ = kind == 2;
    else if (scaled_ != (kind == 2))
      throw input_error(at(names[static_cast<std::size_t>(k)].pos), "ATOMS", shown(names[static_cast<std::size_t>(k)].text),
                        "scaled and unscaled position columns mixed");
    column_[a] = static_cast<std::size_t>(k);
  }
  const std::ptrdiff_t r = find({"radius", "diameter"}, kind);
  if (r < 0)
    throw input_error(at(from), "ATOMS", shown(line.substr(from)), "needs a column radius or diameter");
  diameter_ = kind == 1;
  column_[3] = static_cast<std::size_t>(r);
  n_columns_ = names.size();
}

void DumpParser::atom_line(std::string_view line) {
  static constexpr std::array<const char*, 4> keys{"x", "y", "z", "radius"};
  std::array<double, 4> v{};
  // The columns of one atom line, up to the last one needed.
  const std::size_t needed = 1 + *std::max_element(column_.begin(), column_.end());
  std::vector<Token>& words = words_;  // reused: one allocation for the whole dump
  split_words(line, 0, needed, words);
  if (words.size() < needed)
    throw input_error(at(line.size()), "ATOMS", shown(line),
                      fmt::format("an atom line needs the {} columns of its ATOMS header, found {}", n_columns_, words.size()));
  for (std::size_t k = 0; k < 4; ++k) v[k] = number(words[column_[k]], keys[k]);
  if (diameter_) v[3] *= 0.5;
  if (!(v[3] > 0)) throw input_error(at(words[column_[3]].pos), keys[3], shown(words[column_[3]].text), "must be > 0");
  Vec3 x(v[0], v[1], v[2]);
  if (scaled_) x = packing_.box.lo + x.cwiseProduct(packing_.box.size());
  packing_.spheres.add(x, v[3]);
}

void DumpParser::parse_line(std::string_view line, int number) {
  line_ = number;
  std::size_t i = 0;
  while (i < line.size() && is_blank(line[i])) ++i;
  if (i == line.size()) return;
  if (line.substr(i, 5) == "ITEM:") {
    if (expect_ == Expect::atoms && read_ < count_)
      throw input_error(at(i), "ATOMS", fmt::format("{} atoms", read_), fmt::format("the snapshot has {}", count_));
    if (expect_ == Expect::bounds)
      throw input_error(at(i), "BOX BOUNDS", fmt::format("{} lines", bound_), "needs 3 lines lo hi");
    return item_line(line, i);
  }
  const Tokens t = tokenize(line, i, 3);
  switch (expect_) {
    case Expect::item:
      throw input_error(at(i), "", shown(span_of(line, t)), "expected an ITEM: line (a LAMMPS / LIGGGHTS dump)");
    case Expect::timestep:
      timestep_ = static_cast<std::int64_t>(this->number(t.items[0], "TIMESTEP"));
      expect_ = Expect::item;
      return;
    case Expect::count: {
      const double n = this->number(t.items[0], "NUMBER OF ATOMS");
      if (!(n >= 1 && n <= 1e9 && n == std::floor(n)))
        throw input_error(at(t.items[0].pos), "NUMBER OF ATOMS", shown(t.items[0].text), "must be an integer in [1, 1e9]");
      count_ = static_cast<std::int64_t>(n);
      expect_ = Expect::item;
      return;
    }
    case Expect::bounds: {
      static constexpr std::array<const char*, 3> axes{"x", "y", "z"};
      if (t.count < 2)
        throw input_error(at(t.end), fmt::format("BOX BOUNDS {}", axes[static_cast<std::size_t>(bound_)]),
                          shown(span_of(line, t)), "needs lo hi");
      const double lo = this->number(t.items[0], "lo"), hi = this->number(t.items[1], "hi");
      if (!(lo < hi))
        throw input_error(at(t.items[1].pos), fmt::format("BOX BOUNDS {} hi", axes[static_cast<std::size_t>(bound_)]),
                          shown(t.items[1].text), "must be > lo");
      packing_.box.lo[bound_] = lo;
      packing_.box.hi[bound_] = hi;
      if (++bound_ == 3) expect_ = Expect::item;
      return;
    }
    case Expect::atoms:
      if (read_ >= count_)
        throw input_error(at(i), "ATOMS", shown(span_of(line, t)),
                          fmt::format("more atom lines than the {} of NUMBER OF ATOMS", count_));
      if (bound_ < 3) throw input_error(at(i), "ATOMS", shown(span_of(line, t)), "come before the BOX BOUNDS");
      atom_line(line);
      ++read_;
      return;
  }
}

particles::Packing DumpParser::finish() {
  if (snapshots_ == 0 || expect_ != Expect::atoms || read_ != count_)
    throw input_error({name_}, "", "",
                      fmt::format("an incomplete dump: the last snapshot (timestep {}) has {} of {} atoms", timestep_,
                                  read_, count_));
  if (snapshots_ > 1)
    spdlog::info("{}: {} snapshots; the last one (timestep {}) is read", name_, snapshots_, timestep_);
  return std::move(packing_);
}

/// Feeds `text` to `parser` line by line (1-based numbers) and returns what it made of them.
template <class Parser>
particles::Packing parse_lines(Parser& parser, const std::string& text, const std::string& name) {
  std::size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    if (number == INT_MAX) throw input_error({name}, "", "", "has too many lines");
    const std::size_t end = std::min(text.find('\n', start), text.size());
    parser.parse_line(std::string_view(text).substr(start, end - start), ++number);
    start = end + 1;
  }
  return parser.finish();
}

/// The whole file as a string; InputError naming the file when it cannot be read.
std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw input_error({}, "", path, "is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error({}, "", path, std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw input_error({}, "", path, std::string("cannot read: ") + std::strerror(errno));
  return std::move(contents).str();
}

}  // namespace

particles::Packing parse_packing_text(const std::string& text, const std::string& name) {
  TextParser parser(name);
  return parse_lines(parser, text, name);
}

particles::Packing read_packing_text(const std::string& path) {
  const std::string text = read_whole_file(path);
  if (is_lammps_dump(text)) return parse_lammps_dump(text, path);
  return parse_packing_text(text, path);
}

bool is_lammps_dump(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && text.substr(first).starts_with("ITEM: TIMESTEP");
}

particles::Packing parse_lammps_dump(const std::string& text, const std::string& name) {
  DumpParser parser(name);
  return parse_lines(parser, text, name);
}

void write_packing_text(const std::string& path, const particles::Packing& packing) {
  const detail::PackingArrays a = detail::to_arrays(packing);
  detail::check_packing_arrays(a, path);
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "# pore2field packing: one sphere per line, x y z r [m]\n");
  fmt::format_to(it, "# box {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", a.lo[0], a.lo[1],
                 a.lo[2], a.hi[0], a.hi[1], a.hi[2]);
  if (packing.any_periodic()) {
    fmt::format_to(it, "# periodic");
    for (std::size_t d = 0; d < 3; ++d)
      if (packing.periodic[d]) fmt::format_to(it, " {}", "xyz"[d]);
    fmt::format_to(it, "\n");
  }
  if (packing.sheared())
    fmt::format_to(it, "# shear {} {} {:.17g}\n", "xyz"[packing.shear_flow], "xyz"[packing.shear_gradient],
                   packing.shear_offset);
  for (std::size_t i = 0; i < a.n(); ++i)
    fmt::format_to(it, "{:.17g} {:.17g} {:.17g} {:.17g}\n", a.position[3 * i],
                   a.position[3 * i + 1], a.position[3 * i + 2], a.radius[i]);
  write_text_file_atomically(path, fmt::to_string(out));
}

}  // namespace p2f::io
