#include "config/detail/map_reader.hpp"

#include "config/detail/yaml_document.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>

namespace p2f::config::detail {
namespace {

constexpr std::size_t max_shown = 60;  // characters of a value shown in a message

/// Control characters replaced by '?', cut to max_shown: a message stays one readable line.
std::string printable(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, max_shown)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  if (s.size() > max_shown) out += "...";
  return out;
}

/// Length of the UTF-8 sequence that byte `lead` starts; 0 when it cannot start one.
std::size_t sequence_length(unsigned char lead) {
  if (lead < 0x80) return 1;
  if ((lead & 0xE0) == 0xC0) return 2;
  if ((lead & 0xF0) == 0xE0) return 3;
  if ((lead & 0xF8) == 0xF0) return 4;
  return 0;
}

/// Valid UTF-8 without control characters (what a string setting may hold: it ends up in file
/// names, in HDF5 attributes and in the resolved YAML, which must read back byte for byte).
bool is_printable_utf8(std::string_view s) {
  constexpr std::uint32_t shortest[] = {0, 0, 0x80, 0x800, 0x10000};  // by length: no overlong
  for (std::size_t i = 0; i < s.size();) {
    const auto lead = static_cast<unsigned char>(s[i]);
    const std::size_t n = sequence_length(lead);
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? lead : lead & (0x7Fu >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const auto next = static_cast<unsigned char>(s[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (next & 0x3Fu);
    }
    const bool control = cp < 0x20 || (cp >= 0x7F && cp < 0xA0);  // C0, DEL, C1
    const bool surrogate = cp >= 0xD800 && cp <= 0xDFFF;
    if (cp < shortest[n] || cp > 0x10FFFF || surrogate || control) return false;
    i += n;
  }
  return true;
}

/// yaml-cpp gives quoted scalars the non-specific tag "!" and plain ones "?".
bool is_quoted(const YAML::Node& node) { return node.Tag() == "!"; }

/// "missing value; expected a number" or "expected a number, got a list".
std::string wrong_kind(std::string_view expected, const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return fmt::format("missing value; {}", expected);
  return fmt::format("{}, got {}", expected,
                     node.IsSequence() ? "a list"
                     : node.IsMap()    ? "a mapping"
                                       : "a scalar");
}

/// ".inf", "-Infinity", "nan", "NaN mm": spellings of a non-finite number.
bool spells_non_finite(std::string_view text) {
  std::string word(text.substr(0, text.find(' ')));
  std::transform(word.begin(), word.end(), word.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  std::string_view w = word;
  if (w.starts_with('+') || w.starts_with('-')) w.remove_prefix(1);
  if (w.starts_with('.')) w.remove_prefix(1);
  return w == "inf" || w == "infinity" || w == "nan";
}

/// units' messages end with " in '<text>'"; the config message shows the value already.
std::string without_echo(std::string error) {
  const std::size_t at = error.rfind(" in '");
  if (at != std::string::npos && error.back() == '\'') error.erase(at);
  return error;
}

/// "expected a list of 3 numbers, e.g. [1, 1, 1]", "expected a list, e.g. [1 m, 2 m]".
std::string list_expected(const units::Dimension* dimension, std::size_t exact_size) {
  const std::string unit = dimension != nullptr ? units::si_unit(*dimension) : "";
  const std::string one = unit.empty() ? "1" : fmt::format("1 {}", unit);
  if (exact_size == 0) {
    return unit.empty()
               ? "expected a list of numbers, e.g. [0.5, 1]"
               : fmt::format("expected a list of values in {}, e.g. [{}, 2 {}]", unit, one, unit);
  }
  std::vector<std::string> example(exact_size, one);
  return fmt::format("expected a list of {} {}, e.g. [{}]", exact_size,
                     unit.empty() ? "numbers" : fmt::format("values in {}", unit),
                     fmt::join(example, ", "));
}

InputError key_error(const SourceLocation& where, const std::string& key_path,
                     std::string_view rule) {
  const std::string prefix = where.str();
  return InputError(fmt::format("{}{}{} ({})", prefix, prefix.empty() ? "" : ": ", key_path, rule));
}

std::string list_of_names(const std::vector<std::string_view>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

bool Range::contains(double x) const {
  const bool above = lo_closed ? x >= lo : x > lo;
  const bool below = hi_closed ? x <= hi : x < hi;
  return above && below;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return fmt::format("must be in {}{}, {}{}", lo_closed ? '[' : '(', lo, hi,
                       hi_closed ? ']' : ')');
  }
  if (has_lo) return fmt::format("must be {} {}", lo_closed ? ">=" : ">", lo);
  if (has_hi) return fmt::format("must be {} {}", hi_closed ? "<=" : "<", hi);
  return {};
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment: Levenshtein plus transposition of two adjacent characters
  // ("bleu" -> "blue" is one edit), three rolling rows.
  std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string_view closest_match(std::string_view word,
                               const std::vector<std::string_view>& candidates) {
  const auto lower = [](std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string w = lower(word);
  constexpr std::size_t min_prefix = 3;  // "mono" -> "monodisperse", but not "m" -> "monodisperse"
  if (w.size() >= min_prefix) {
    for (const std::string_view c : candidates) {
      if (lower(c).starts_with(w)) return c;
    }
  }
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string_view c : candidates) {
    const std::size_t d = edit_distance(w, lower(c));
    const std::size_t allowed = std::max<std::size_t>(1, std::max(w.size(), c.size()) / 3);
    if (d <= allowed && d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

std::string value_text(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) {
    return is_quoted(node) ? fmt::format("\"{}\"", printable(node.Scalar()))
                           : printable(node.Scalar());
  }
  if (node.IsMap()) return "{...}";
  constexpr std::size_t max_items = 8;
  if (node.size() > max_items) return "[...]";
  std::string items;
  for (const YAML::Node& item : node) {
    if (!item.IsScalar()) return "[...]";
    items += (items.empty() ? "" : ", ") + item.Scalar();
  }
  return items.size() > max_shown ? "[...]" : fmt::format("[{}]", printable(items));
}

std::optional<SourceLocation> ReadContext::origin_of(const YAML::Node& node) const {
  for (const auto& [set, option] : origins)
    if (set.is(node)) return SourceLocation{option, 0, 0};
  return std::nullopt;
}

SourceLocation ReadContext::locate(const YAML::Node& node) const {
  if (std::optional<SourceLocation> option = origin_of(node)) return *option;
  return location_of(node.Mark(), file);
}

MapReader::MapReader(const YAML::Node& node, std::string path, ReadContext& context,
                     SourceLocation where)
    : path_(std::move(path)), context_(context), where_(std::move(where)) {
  if (where_.file.empty()) where_.file = context_.file;
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    finished_ = true;
    throw input_error(context_.locate(node), path_, value_text(node),
                      path_.empty() ? "a scenario must be a mapping of sections: psd, cloud, output"
                                    : "must be a mapping: one 'key: value' per line");
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;  // a copy: `it->` yields a temporary proxy
    const SourceLocation at = context_.locate(key);
    if (!key.IsScalar() || key.Scalar().empty()) {
      finished_ = true;
      throw input_error(at, "", value_text(key), "a key must be a plain word");
    }
    for (const Item& seen : items_) {
      if (seen.key == key.Scalar()) {
        finished_ = true;
        throw key_error(at, key_path(printable(seen.key)),
                        fmt::format("duplicate key; first given at line {}",
                                    context_.locate(seen.key_node).line));
      }
    }
    items_.push_back(Item{key.Scalar(), key, YAML::Node(it->second), false});
  }
}

MapReader::~MapReader() {
  assert((finished_ || std::uncaught_exceptions() > uncaught_at_start_) &&
         "MapReader::finish() was not called");
}

bool MapReader::has(std::string_view key) const {
  return std::any_of(items_.begin(), items_.end(), [&](const Item& i) { return i.key == key; });
}

MapReader::Item* MapReader::take(std::string_view key) {
  assert(std::find(known_.begin(), known_.end(), key) == known_.end() && "key read twice");
  known_.emplace_back(key);
  for (Item& item : items_) {
    if (item.key == key) {
      item.used = true;
      return &item;
    }
  }
  return nullptr;
}

std::string MapReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

SourceLocation MapReader::value_location(const Item& item) const {
  if (std::optional<SourceLocation> option = context_.origin_of(item.value)) return *option;
  // A null value's mark is where the parser noticed it is missing (often the next line).
  const SourceLocation at = context_.locate(item.value);
  if (at.line > 0 && !item.value.IsNull()) return at;
  return context_.locate(item.key_node);
}

void MapReader::fail(const Item& item, std::string_view rule) const {
  throw input_error(value_location(item), key_path(item.key), value_text(item.value), rule);
}

void MapReader::fail_at(const YAML::Node& node, const std::string& key,
                        std::string_view rule) const {
  throw input_error(context_.locate(node), key, value_text(node), rule);
}

std::vector<std::string> MapReader::keys() const {
  std::vector<std::string> out;
  for (const Item& item : items_) out.push_back(item.key);
  return out;
}

MapReader MapReader::section(std::string_view key) {
  const Item* item = take(key);
  if (item == nullptr) return MapReader(YAML::Node(), key_path(key), context_);
  return MapReader(item->value, key_path(key), context_,
                   context_.locate(item->key_node));
}

double MapReader::read_quantity(const YAML::Node& node, const std::string& key,
                                const units::Dimension* dimension, const Range& rule,
                                const SourceLocation& where_if_null) const {
  const bool plain = dimension == nullptr || *dimension == units::dimensionless;
  const std::string expected =
      plain ? std::string("expected a number")
            : fmt::format("expected {}, e.g. '1 {}'", units::describe(*dimension),
                          units::si_unit(*dimension));
  if (node.IsNull()) throw input_error(where_if_null, key, "null", wrong_kind(expected, node));
  if (!node.IsScalar()) fail_at(node, key, wrong_kind(expected, node));
  const std::string& text = node.Scalar();
  std::string error;
  std::optional<double> v = units::parse_number(text, error);  // a plain number is in SI
  if (!v && dimension != nullptr) v = units::parse_as(text, *dimension, error);
  if (!v) {
    if (spells_non_finite(text)) fail_at(node, key, "must be finite");
    if (error.starts_with("expected a number") || error.starts_with("empty value")) {
      fail_at(node, key, expected);
    }
    fail_at(node, key, without_echo(error));
  }
  if (!rule.contains(*v)) fail_at(node, key, rule.describe());
  return *v;
}

void MapReader::quantity(std::string_view key, double& value, const units::Dimension& dimension,
                         const Range& rule) {
  if (const Item* item = take(key)) {
    value = read_quantity(item->value, key_path(key), &dimension, rule, value_location(*item));
  }
  assert(std::isfinite(value) && "a default must be finite: the resolved YAML must read back");
  const std::string unit = units::si_unit(dimension);
  record(key, {number_text(value)}, false, false, unit.empty() ? "" : fmt::format("[{}]", unit));
}

void MapReader::number(std::string_view key, double& value, const Range& rule) {
  if (const Item* item = take(key)) {
    value = read_quantity(item->value, key_path(key), nullptr, rule, value_location(*item));
  }
  assert(std::isfinite(value) && "a default must be finite: the resolved YAML must read back");
  record(key, {number_text(value)}, false, false, "");
}

template <class Int>
void MapReader::read_integer(std::string_view key, Int& value, const Range& rule) {
  if (const Item* item = take(key)) {
    if (!item->value.IsScalar()) fail(*item, wrong_kind("expected an integer", item->value));
    std::string_view text = item->value.Scalar();
    if (text.starts_with('+')) text.remove_prefix(1);
    Int parsed{};
    const auto r = std::from_chars(text.data(), text.data() + text.size(), parsed);
    const bool digits = !text.empty() && text.find_first_not_of("-0123456789") == text.npos &&
                        text.find('-', 1) == text.npos && text != "-";
    if (!digits) fail(*item, "must be an integer");
    if (r.ec != std::errc{} || r.ptr != text.data() + text.size()) {
      fail(*item, fmt::format("must be an integer in [{}, {}]", std::numeric_limits<Int>::min(),
                              std::numeric_limits<Int>::max()));
    }
    if (!rule.contains(static_cast<double>(parsed))) fail(*item, rule.describe());
    value = parsed;
  }
  record(key, {fmt::format("{}", value)}, false, false, "");
}

void MapReader::integer(std::string_view key, int& value, const Range& rule) {
  read_integer(key, value, rule);
}

void MapReader::integer(std::string_view key, std::int64_t& value, const Range& rule) {
  read_integer(key, value, rule);
}

void MapReader::integer(std::string_view key, std::uint64_t& value, const Range& rule) {
  read_integer(key, value, rule);
}

void MapReader::boolean(std::string_view key, bool& value) {
  if (const Item* item = take(key)) {
    const std::string& text = scalar(*item, "expected true or false");
    const bool is_true = text == "true" || text == "True" || text == "TRUE";
    const bool is_false = text == "false" || text == "False" || text == "FALSE";
    if (!is_true && !is_false) fail(*item, "must be true or false");
    if (is_quoted(item->value)) fail(*item, "must be true or false, without quotes");
    value = is_true;
  }
  record(key, {value ? "true" : "false"}, false, false, "");
}

void MapReader::string(std::string_view key, std::string& value) {
  if (const Item* item = take(key)) {
    const std::string& text = scalar(*item, "expected a string");
    if (!is_printable_utf8(text)) {
      fail(*item, "must be printable UTF-8 text without control characters");
    }
    value = text;
  }
  record(key, {value}, false, true, "");
}

const std::string& MapReader::scalar(const Item& item, std::string_view expected) const {
  if (!item.value.IsScalar()) fail(item, wrong_kind(expected, item.value));
  return item.value.Scalar();
}

std::size_t MapReader::choice(std::string_view key, const std::vector<std::string_view>& names,
                              std::size_t default_index) {
  assert(default_index < names.size() && "the default value is not in the table");
  std::size_t index = default_index;
  if (const Item* item = take(key)) {
    const std::string& text =
        scalar(*item, fmt::format("expected one of {}", list_of_names(names)));
    const auto it = std::find(names.begin(), names.end(), text);
    if (it == names.end()) {
      const std::string_view guess = closest_match(text, names);
      fail(*item, fmt::format("must be one of {}{}", list_of_names(names),
                              guess.empty() ? "" : fmt::format("; did you mean '{}'?", guess)));
    }
    index = static_cast<std::size_t>(it - names.begin());
  }
  record(key, {std::string(names[index])}, false, false,
         fmt::format("{}", fmt::join(names, " | ")));
  return index;
}

void MapReader::read_list(std::string_view key, std::vector<double>& values,
                          const units::Dimension* dimension, const Range& rule,
                          std::size_t exact_size) {
  if (const Item* item = take(key)) {
    const YAML::Node& node = item->value;
    if (!node.IsSequence() || (exact_size > 0 && node.size() != exact_size)) {
      fail(*item, list_expected(dimension, exact_size));
    }
    std::vector<double> parsed;
    for (const YAML::Node& element : node) {
      parsed.push_back(read_quantity(element, fmt::format("{}[{}]", key_path(key), parsed.size()),
                                     dimension, rule, value_location(*item)));
    }
    values = std::move(parsed);
  }
  std::vector<std::string> texts;
  for (const double v : values) texts.push_back(number_text(v));
  const std::string unit = dimension != nullptr ? units::si_unit(*dimension) : "";
  record(key, std::move(texts), true, false, unit.empty() ? "" : fmt::format("[{}]", unit));
}

void MapReader::quantity_list(std::string_view key, std::vector<double>& values,
                              const units::Dimension& dimension, const Range& rule) {
  read_list(key, values, &dimension, rule, 0);
}

void MapReader::number_list(std::string_view key, std::vector<double>& values, const Range& rule) {
  read_list(key, values, nullptr, rule, 0);
}

void MapReader::vec3(std::string_view key, Vec3& value, const Range& rule) {
  std::vector<double> v{value.x(), value.y(), value.z()};
  read_list(key, v, nullptr, rule, 3);
  value = Vec3(v[0], v[1], v[2]);
}

void MapReader::vec3(std::string_view key, Vec3& value, const units::Dimension& dimension,
                     const Range& rule) {
  std::vector<double> v{value.x(), value.y(), value.z()};
  read_list(key, v, &dimension, rule, 3);
  value = Vec3(v[0], v[1], v[2]);
}

void MapReader::record(std::string_view key, std::vector<std::string> values, bool is_list,
                       bool is_text, std::string comment) {
  context_.resolved.add(
      ResolvedEntry{key_path(key), std::move(values), is_list, is_text, std::move(comment)});
}

void MapReader::finish() {
  finished_ = true;
  for (const Item& item : items_) {
    if (item.used) continue;
    const std::vector<std::string_view> candidates(known_.begin(), known_.end());
    const std::string_view guess = closest_match(item.key, candidates);
    const std::string rule =
        !guess.empty() ? fmt::format("unknown key; did you mean '{}'?", guess)
        : candidates.empty()
            ? std::string("unknown key; this section takes no keys")
            : fmt::format("unknown key; expected one of {}", list_of_names(candidates));
    throw key_error(context_.locate(item.key_node), key_path(printable(item.key)),
                    rule);
  }
}

InputError MapReader::relocated(const InputError& e) const {
  const std::string message = e.what();
  // The message starts with the key path it names: "psd.sieve_passing[3] = 0.9 (...)".
  std::string_view key = std::string_view(message).substr(0, message.find_first_of(" ["));
  SourceLocation where = where_;
  const std::string prefix = path_.empty() ? "" : path_ + ".";
  if (key.starts_with(prefix)) {
    key.remove_prefix(prefix.size());
    for (const Item& item : items_) {
      if (item.key == key) where = value_location(item);
    }
  }
  const std::string at = where.str();
  return InputError(at.empty() ? message : fmt::format("{}: {}", at, message));
}

}  // namespace p2f::config::detail
