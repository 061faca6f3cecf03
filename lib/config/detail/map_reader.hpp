#pragma once
/// \file Reading a YAML mapping into a Params struct, field by field (private to lib/config).
///
/// The pattern every section reader follows (see particles_sections.cpp):
/// ```
/// void read_section(MapReader& r, particles::PsdParams& p) {
///   r.enumeration("kind", p.kind, {{"monodisperse", PsdKind::monodisperse}, ...});
///   r.quantity("diameter", p.diameter, units::length, Positive{});
///   r.number("fine_mass_ratio", p.fine_mass_ratio, InRange{0, 1});
///   r.quantity_list("sieve_diameters", p.sieve_diameters, units::length, Positive{});
///   r.finish();                       // unknown keys -> error with the closest key suggested
///   r.check([&] { p.validate(); });   // cross-field rules, located in the file
/// }
/// ```
/// Each reader function leaves the field at its default when the key is absent, and records
/// the resolved value (given or default, in SI) into the document's ResolvedTree. Every problem
/// throws an InputError `file:line:col: section.key = value (rule)` at the first one found.

#include "config/detail/resolved_tree.hpp"
#include "core/error.hpp"
#include "core/types.hpp"
#include "core/units.hpp"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace p2f::config::detail {

/// An interval a number must lie in; each end open or closed, infinite ends meaning no bound.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();  ///< Lower bound.
  double hi = std::numeric_limits<double>::infinity();   ///< Upper bound.
  bool lo_closed = true;                                 ///< Whether `lo` itself is allowed.
  bool hi_closed = true;                                 ///< Whether `hi` itself is allowed.

  /// True when `x` lies in the interval (never for NaN).
  bool contains(double x) const;
  /// The rule in words: "must be > 0", "must be >= 1", "must be in [0, 1]", "must be in
  /// (0.5, 1)"; empty when unbounded.
  std::string describe() const;
};

/// No bound.
struct AnyValue : Range {};
/// x > 0.
struct Positive : Range {
  Positive() : Range{0.0, std::numeric_limits<double>::infinity(), false, true} {}
};
/// x >= 0.
struct NonNegative : Range {
  NonNegative() : Range{0.0, std::numeric_limits<double>::infinity(), true, true} {}
};
/// lo <= x <= hi.
struct InRange : Range {
  InRange(double lower, double upper) : Range{lower, upper, true, true} {}
};
/// lo < x < hi.
struct InOpenRange : Range {
  InOpenRange(double lower, double upper) : Range{lower, upper, false, false} {}
};
/// x >= lo.
struct AtLeast : Range {
  explicit AtLeast(double lower)
      : Range{lower, std::numeric_limits<double>::infinity(), true, true} {}
};
/// x > lo.
struct GreaterThan : Range {
  explicit GreaterThan(double lower)
      : Range{lower, std::numeric_limits<double>::infinity(), false, true} {}
};

/// What every reader of one document shares: the file name for messages and the settings read.
struct ReadContext {
  std::string file;       ///< Name used in messages ("case.yaml", "<string>").
  ResolvedTree resolved;  ///< Every setting read so far.
  /// Nodes set by an override (a command-line option), with the option that set them.
  std::vector<std::pair<YAML::Node, std::string>> origins;

  /// The option that set `node`, when an override did.
  std::optional<SourceLocation> origin_of(const YAML::Node& node) const;
  /// Where `node` came from: its option, or file:line:col.
  SourceLocation locate(const YAML::Node& node) const;
};

/// Reads the keys of one YAML mapping (a section) into typed fields.
///
/// Construction checks that the node is a mapping (or null: an absent or empty section, all
/// defaults), that every key is a plain scalar and that no key is given twice. Each reader
/// function consumes one key; finish() rejects the keys nobody consumed. A reader that is
/// destroyed without finish() (other than by an exception) is a programmer error (debug assert).
class MapReader {
 public:
  /// `node`: the mapping; `path`: its key path ("psd"; "" for the document root);
  /// `where`: where the section's key is, for messages about the section as a whole.
  MapReader(const YAML::Node& node, std::string path, ReadContext& context,
            SourceLocation where = {});
  ~MapReader();
  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;

  /// Key path of this mapping ("psd"; "" for the root).
  const std::string& path() const { return path_; }
  /// Where this mapping's key is in the file (file only when the section is absent).
  const SourceLocation& location() const { return where_; }
  /// True when the mapping has a key `key` (consumed or not).
  bool has(std::string_view key) const;

  /// Every key of the mapping, in file order (for mappings whose keys are names, e.g. stages).
  std::vector<std::string> keys() const;

  /// The sub-mapping under `key` (absent or null: empty, all defaults). Call finish() on it.
  MapReader section(std::string_view key);

  /// A physical quantity: a plain number, taken in SI (5e-4), or a number with units of
  /// dimension `dimension` ("0.5 mm", quoted or not), converted to SI, within `rule`.
  void quantity(std::string_view key, double& value, const units::Dimension& dimension,
                const Range& rule = AnyValue{});
  /// A plain number without unit within `rule`.
  void number(std::string_view key, double& value, const Range& rule = AnyValue{});
  /// A decimal integer (no fraction, no exponent) within `rule` and the type's range.
  void integer(std::string_view key, int& value, const Range& rule = AnyValue{});
  void integer(std::string_view key, std::int64_t& value, const Range& rule = AnyValue{});
  void integer(std::string_view key, std::uint64_t& value, const Range& rule = AnyValue{});
  /// `true` or `false` (YAML 1.2 core schema: also True/TRUE/False/FALSE; not yes/no/on/off).
  void boolean(std::string_view key, bool& value);
  /// Any scalar as text: printable UTF-8, no control characters.
  void string(std::string_view key, std::string& value);
  /// A list of quantities (`[0.5 mm, 1 mm]`), each converted to SI and within `rule`.
  void quantity_list(std::string_view key, std::vector<double>& values,
                     const units::Dimension& dimension, const Range& rule = AnyValue{});
  /// A list of plain numbers, each within `rule`.
  void number_list(std::string_view key, std::vector<double>& values,
                   const Range& rule = AnyValue{});
  /// A list of exactly 3 plain numbers, each within `rule`.
  void vec3(std::string_view key, Vec3& value, const Range& rule = AnyValue{});
  /// A list of exactly 3 quantities of `dimension`, each within `rule`.
  void vec3(std::string_view key, Vec3& value, const units::Dimension& dimension,
            const Range& rule = AnyValue{});

  /// One name of `table`, stored as its value. The default written to the resolved tree is the
  /// name of `value`'s initial value, which must be in the table.
  template <class Enum>
  void enumeration(std::string_view key, Enum& value,
                   std::initializer_list<std::pair<std::string_view, Enum>> table) {
    std::vector<std::string_view> names;
    std::size_t chosen = table.size();
    for (const auto& [name, v] : table) {
      if (v == value) chosen = names.size();
      names.push_back(name);
    }
    chosen = choice(key, names, chosen);
    value = (table.begin() + static_cast<std::ptrdiff_t>(chosen))->second;
  }

  /// Rejects the first key (in file order) that no reader function consumed:
  /// `case.yaml:3:3: psd.diamter (unknown key; did you mean 'diameter'?)`.
  void finish();

  /// Runs `validate` (cross-field rules, e.g. `[&] { p.validate(); }`); an InputError it throws
  /// (without location) is rethrown prefixed with the location of the key it names when that
  /// key is in this mapping, else with the section's location.
  template <class Validate>
  void check(Validate&& validate) const {
    try {
      std::forward<Validate>(validate)();
    } catch (const InputError& e) {
      throw relocated(e);
    }
  }

 private:
  struct Item {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
    bool used = false;
  };

  Item* take(std::string_view key);
  std::string key_path(std::string_view key) const;
  SourceLocation value_location(const Item& item) const;
  [[noreturn]] void fail(const Item& item, std::string_view rule) const;
  [[noreturn]] void fail_at(const YAML::Node& node, const std::string& key,
                            std::string_view rule) const;
  const std::string& scalar(const Item& item, std::string_view expected) const;
  double read_quantity(const YAML::Node& node, const std::string& key,
                       const units::Dimension* dimension, const Range& rule,
                       const SourceLocation& where_if_null) const;
  void read_list(std::string_view key, std::vector<double>& values,
                 const units::Dimension* dimension, const Range& rule, std::size_t exact_size);
  std::size_t choice(std::string_view key, const std::vector<std::string_view>& names,
                     std::size_t default_index);
  template <class Int>
  void read_integer(std::string_view key, Int& value, const Range& rule);
  void record(std::string_view key, std::vector<std::string> values, bool is_list, bool is_text,
              std::string unit);
  InputError relocated(const InputError& e) const;

  std::vector<Item> items_;
  std::vector<std::string> known_;  ///< Every key a reader function asked for (for finish()).
  std::string path_;
  ReadContext& context_;
  SourceLocation where_;
  bool finished_ = false;
  int uncaught_at_start_ = std::uncaught_exceptions();
};

/// Edit distance between `a` and `b`: insertions, deletions, substitutions and transpositions
/// of adjacent characters each count 1 (optimal string alignment distance).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` when it is a likely typo, else empty: the first candidate
/// that `word` (3 characters or more) begins, else the one at the smallest case-insensitive
/// edit distance when that distance is at most max(1, length / 3).
std::string_view closest_match(std::string_view word,
                               const std::vector<std::string_view>& candidates);

/// How a node is shown in messages: the scalar text (in double quotes when quoted in the file;
/// control characters replaced by '?', cut to 60 characters), `[1, 2, 3]` for a short list of
/// scalars, `[...]`, `{...}`, or `null`.
std::string value_text(const YAML::Node& node);

}  // namespace p2f::config::detail
