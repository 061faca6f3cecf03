// Text packings: `x y z r` per line (the format Yade users exchange), parsed with
// std::from_chars so that reading is locale-independent and fast.
#include "io/packing_file.hpp"

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/detail/packing_arrays.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string_view>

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

  const std::string& name_;
  int line_ = 0;
  particles::Packing packing_;
  std::optional<Box> box_;
  int box_line_ = 0;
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
  const Tokens t = tokenize(line, 0, 4);
  if (t.count < 4)
    throw input_error(at(t.end), "", shown(span_of(line, t)),
                      fmt::format("a sphere line needs 4 columns x y z r, found {}", t.count));
  std::array<double, 4> v{};
  for (std::size_t k = 0; k < 4; ++k) v[k] = number(t.items[k], keys[k]);
  if (!(v[3] > 0)) throw input_error(at(t.items[3].pos), "r", shown(t.items[3].text), "must be > 0");
  packing_.spheres.add(Vec3(v[0], v[1], v[2]), v[3]);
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
}

particles::Packing TextParser::finish() {
  if (packing_.spheres.empty())
    throw input_error({name_}, "", "",
                      "contains no sphere (expected lines 'x y z r', '#' comments, an optional "
                      "'# box xmin ymin zmin xmax ymax zmax' line)");
  if (box_) {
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
  return std::move(packing_);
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

particles::Packing read_packing_text(const std::string& path) {
  return parse_packing_text(read_whole_file(path), path);
}

void write_packing_text(const std::string& path, const particles::Packing& packing) {
  const detail::PackingArrays a = detail::to_arrays(packing);
  detail::check_packing_arrays(a, path);
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "# pore2field packing: one sphere per line, x y z r [m]\n");
  fmt::format_to(it, "# box {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", a.lo[0], a.lo[1],
                 a.lo[2], a.hi[0], a.hi[1], a.hi[2]);
  for (std::size_t i = 0; i < a.n(); ++i)
    fmt::format_to(it, "{:.17g} {:.17g} {:.17g} {:.17g}\n", a.position[3 * i],
                   a.position[3 * i + 1], a.position[3 * i + 2], a.radius[i]);
  write_text_file_atomically(path, fmt::to_string(out));
}

}  // namespace p2f::io
