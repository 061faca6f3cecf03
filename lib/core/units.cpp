#include "core/units.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <numbers>
#include <system_error>

// Exactness: a unit's scale is kept as `mantissa * 10^exp10`. The decimal exponents of the number
// and of every prefix and unit are added and the number is converted once, so "0.63 mm" gives
// exactly the double nearest to 0.63e-3 (the same as writing 0.00063), not 0.63 * 1e-3 rounded
// twice. Only the few non-decimal scales (min, h, darcy, deg) cost one extra rounding.

namespace p2f::units {

Dimension Dimension::operator*(const Dimension& o) const {
  return {{exponent[0] + o.exponent[0], exponent[1] + o.exponent[1], exponent[2] + o.exponent[2]}};
}

Dimension Dimension::operator/(const Dimension& o) const {
  return {{exponent[0] - o.exponent[0], exponent[1] - o.exponent[1], exponent[2] - o.exponent[2]}};
}

Dimension Dimension::pow(int n) const {
  return {{exponent[0] * n, exponent[1] * n, exponent[2] * n}};
}

namespace {

/// The largest exponent magnitude of a unit factor and of a whole unit's dimension.
constexpr int kMaxExponent = 12;

/// Base symbols in the order str() writes them (kg first: "kg m^-1 s^-2").
struct BaseSymbol {
  int index;
  std::string_view symbol;
};
constexpr BaseSymbol kBaseOrder[] = {{1, "kg"}, {0, "m"}, {2, "s"}};

/// Joins the base symbols with their exponents, e.g. "kg m^-1 s^-2" (separator " ") or
/// "kg*m^-1*s^-2" (separator "*").
std::string exponent_form(const Dimension& d, std::string_view separator) {
  std::string out;
  for (const auto& [index, symbol] : kBaseOrder) {
    const int e = d.exponent[static_cast<std::size_t>(index)];
    if (e == 0) continue;
    if (!out.empty()) out += separator;
    out += symbol;
    if (e != 1) out += fmt::format("^{}", e);
  }
  return out;
}

struct NamedDimension {
  Dimension dimension;
  std::string_view name;
  std::string_view unit;
};

constexpr NamedDimension kNamed[] = {
    {dimensionless, "dimensionless", ""},
    {length, "length", "m"},
    {area, "area", "m^2"},
    {volume, "volume", "m^3"},
    {mass, "mass", "kg"},
    {time, "time", "s"},
    {frequency, "frequency", "1/s"},
    {velocity, "velocity", "m/s"},
    {acceleration, "acceleration", "m/s^2"},
    {force, "force", "N"},
    {pressure, "pressure", "Pa"},
    {density, "density", "kg/m^3"},
    {viscosity, "viscosity", "Pa*s"},
    {stiffness, "stiffness", "N/m"},
    {flow_rate, "flow rate", "m^3/s"},
    {pressure_gradient, "pressure gradient", "Pa/m"},
    {Dimension{{2, 1, -2}}, "energy", "J"},
};

const NamedDimension* find_named(const Dimension& d) {
  for (const auto& n : kNamed) {
    if (n.dimension == d) return &n;
  }
  return nullptr;
}

/// Scale of a unit relative to SI: mantissa * 10^exp10 (see the note at the top of the file).
struct Scale {
  double mantissa = 1.0;
  int exp10 = 0;
};

struct UnitSymbol {
  std::string_view symbol;
  Scale scale;
  Dimension dimension;
  bool prefixable;
};

constexpr double kDarcyMantissa = 9.869233;  // 1 darcy = 9.869233e-13 m^2 (0.9869233 um^2)

constexpr UnitSymbol kUnits[] = {
    {"m", {1.0, 0}, length, true},
    {"g", {1.0, -3}, mass, true},
    {"s", {1.0, 0}, time, true},
    {"min", {60.0, 0}, time, false},
    {"h", {3600.0, 0}, time, false},
    {"Hz", {1.0, 0}, frequency, true},
    {"N", {1.0, 0}, force, true},
    {"Pa", {1.0, 0}, pressure, true},
    {"J", {1.0, 0}, Dimension{{2, 1, -2}}, true},
    {"bar", {1.0, 5}, pressure, true},
    {"P", {1.0, -1}, viscosity, true},
    {"L", {1.0, -3}, volume, true},
    {"darcy", {kDarcyMantissa, -13}, area, true},
    {"rad", {1.0, 0}, dimensionless, true},
    {"deg", {std::numbers::pi / 180.0, 0}, dimensionless, false},
};

struct Prefix {
  std::string_view symbol;
  int exp10;
};

constexpr Prefix kPrefixes[] = {
    {"G", 9},
    {"M", 6},
    {"k", 3},
    {"h", 2},
    {"c", -2},
    {"m", -3},
    {"u", -6},
    {"\xC2\xB5", -6} /* U+00B5 micro sign */,
    {"\xCE\xBC", -6} /* U+03BC mu */,
    {"n", -9},
    {"p", -12},
};

const UnitSymbol* find_unit(std::string_view symbol) {
  for (const auto& u : kUnits) {
    if (u.symbol == symbol) return &u;
  }
  return nullptr;
}

/// A unit symbol with its prefix resolved. An exact symbol wins over prefix + symbol, so "min"
/// is a minute, "Pa" a pascal, "h" an hour, while "mm" is a millimetre and "mPa" a millipascal.
std::optional<Quantity> lookup(std::string_view symbol, Scale& scale) {
  if (const UnitSymbol* u = find_unit(symbol)) {
    scale = u->scale;
    return Quantity{1.0, u->dimension};
  }
  for (const auto& p : kPrefixes) {
    if (symbol.size() <= p.symbol.size() || !symbol.starts_with(p.symbol)) continue;
    const UnitSymbol* u = find_unit(symbol.substr(p.symbol.size()));
    if (u != nullptr && u->prefixable) {
      scale = {u->scale.mantissa, u->scale.exp10 + p.exp10};
      return Quantity{1.0, u->dimension};
    }
  }
  return std::nullopt;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_ascii_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

/// Length of the UTF-8 micro / mu sign starting at `s`, or 0.
std::size_t micro_sign_length(std::string_view s) {
  if (s.starts_with("\xC2\xB5") || s.starts_with("\xCE\xBC")) return 2;
  return 0;
}

std::string_view trim(std::string_view s) {
  const std::size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

/// Messages quote the input; a long input is cut so that one message stays one line.
std::string quoted(std::string_view text) {
  constexpr std::size_t max_shown = 40;
  if (text.size() <= max_shown) return fmt::format("'{}'", text);
  return fmt::format("'{}...'", text.substr(0, max_shown));
}

/// Splits a decimal number at the start of `text`: [sign] digits [. digits] [e [sign] digits].
struct NumberToken {
  std::string_view mantissa;  ///< Sign, digits and decimal point.
  long long exponent = 0;     ///< Value of the e-part (0 when absent).
  std::size_t length = 0;     ///< Characters consumed; 0 when `text` does not start a number.
  bool exponent_overflow = false;
};

NumberToken scan_number(std::string_view text) {
  NumberToken t;
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < text.size() && is_digit(text[i])) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && is_digit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return t;
  t.mantissa = text.substr(0, i);
  std::size_t j = i;
  if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
    ++j;
    const std::size_t sign_at = j;
    if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
    const std::size_t digits_at = j;
    while (j < text.size() && is_digit(text[j])) ++j;
    if (j > digits_at) {
      const char* first = text.data() + (text[sign_at] == '+' ? digits_at : sign_at);
      const auto r = std::from_chars(first, text.data() + j, t.exponent);
      constexpr long long max_exponent = 100000;  // far beyond any double, and no overflow
      t.exponent_overflow =
          r.ec != std::errc{} || t.exponent > max_exponent || t.exponent < -max_exponent;
      i = j;
    }
  }
  t.length = i;
  return t;
}

/// Converts mantissa * 10^exp10 with one rounding; nullopt when not representable.
std::optional<double> to_double(std::string_view mantissa, long long exp10) {
  std::string digits(mantissa.starts_with('+') ? mantissa.substr(1) : mantissa);
  digits += fmt::format("e{}", exp10);
  double value = 0.0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (r.ec != std::errc{} || r.ptr != digits.data() + digits.size()) return std::nullopt;
  if (!std::isfinite(value) || std::fpclassify(value) == FP_SUBNORMAL) return std::nullopt;
  return value;
}

/// Recursive-descent parser of "number [unit expression]"; see units.hpp for the grammar.
class QuantityParser {
 public:
  explicit QuantityParser(std::string_view text) : text_(text) {}

  ParseResult parse();

 private:
  bool parse_unit_expression();
  bool parse_factor(bool first, int sign);
  bool parse_exponent(int& exponent);
  void skip_spaces() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  bool at_end() const { return pos_ >= text_.size(); }
  bool fail(std::string message) {
    error_ = fmt::format("{} in {}", message, quoted(text_));
    return false;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  Dimension dimension_;
  long long exp10_ = 0;
  double mantissa_ = 1.0;
  std::string error_;
};

ParseResult QuantityParser::parse() {
  text_ = trim(text_);
  if (text_.empty()) return {std::nullopt, "empty value: expected a number"};
  const NumberToken number = scan_number(text_);
  const auto plain = number.exponent_overflow || number.length == 0
                         ? std::nullopt
                         : to_double(number.mantissa, number.exponent);
  if (number.length == 0) fail("expected a number");
  if (number.length > 0 && !plain) fail("number out of range");
  if (!plain) return {std::nullopt, error_};
  pos_ = number.length;
  skip_spaces();
  if (!at_end() && !parse_unit_expression()) return {std::nullopt, error_};
  if (*plain == 0.0) return {Quantity{*plain, dimension_}, {}};  // keeps the sign of -0

  const auto decimal = to_double(number.mantissa, number.exponent + exp10_);
  const double value = decimal ? *decimal * mantissa_ : 0.0;
  if (!std::isnormal(value)) {
    fail("value out of range after unit conversion");
    return {std::nullopt, error_};
  }
  return {Quantity{value, dimension_}, {}};
}

bool QuantityParser::parse_unit_expression() {
  if (text_[pos_] == '*' || text_[pos_] == '/') {
    return fail(
        fmt::format("a unit must come before '{}' (write '5 1/s', not '5/s')", text_[pos_]));
  }
  if (!parse_factor(true, 1)) return false;
  for (;;) {
    skip_spaces();
    if (at_end()) return true;
    const char op = text_[pos_];
    if (op != '*' && op != '/') {
      if (is_ascii_letter(op) || micro_sign_length(text_.substr(pos_)) > 0) {
        return fail("join unit factors with '*' or '/'");
      }
      return fail(fmt::format("unexpected '{}'", op));
    }
    ++pos_;
    skip_spaces();
    if (!parse_factor(false, op == '/' ? -1 : 1)) return false;
  }
}

bool QuantityParser::parse_factor(bool first, int sign) {
  if (at_end()) return fail("missing unit after the operator");
  // "1/s": the leading 1 stands for the dimensionless unit.
  if (first && text_[pos_] == '1') {
    ++pos_;
    skip_spaces();
    if (!at_end() && text_[pos_] == '/') return true;
    return fail("a unit expression may start with '1' only before '/' (as in '1/s')");
  }
  const std::size_t begin = pos_;
  while (!at_end()) {
    if (is_ascii_letter(text_[pos_])) {
      ++pos_;
    } else if (const std::size_t n = micro_sign_length(text_.substr(pos_)); n > 0) {
      pos_ += n;
    } else {
      break;
    }
  }
  const std::string_view symbol = text_.substr(begin, pos_ - begin);
  if (symbol.empty())
    return fail(fmt::format("unexpected '{}' where a unit was expected", text_[pos_]));
  Scale scale;
  const auto unit = lookup(symbol, scale);
  if (!unit) return fail(fmt::format("unknown unit {}", quoted(symbol)));
  int exponent = 1;
  if (!at_end() && text_[pos_] == '^' && !parse_exponent(exponent)) return false;
  if (!at_end() && is_digit(text_[pos_])) {
    return fail(fmt::format("write exponents with '^' (e.g. '{}^3')", symbol.substr(0, 8)));
  }
  exponent *= sign;
  dimension_ = dimension_ * unit->dimension.pow(exponent);
  // The product keeps the rule of a written exponent, so that every quantity accepted can be
  // written back in SI ("<value> kg^a*m^b*s^c") and read again.
  for (int e : dimension_.exponent)
    if (e > kMaxExponent || e < -kMaxExponent)
      return fail(fmt::format("the unit's dimension {} has an exponent above {} in magnitude",
                              dimension_.str(), kMaxExponent));
  exp10_ += static_cast<long long>(scale.exp10) * exponent;
  mantissa_ *= std::pow(scale.mantissa, exponent);
  return true;
}

bool QuantityParser::parse_exponent(int& exponent) {
  constexpr int max_exponent = kMaxExponent;
  ++pos_;  // '^'
  std::size_t end = pos_;
  if (end < text_.size() && (text_[end] == '-' || text_[end] == '+')) ++end;
  const std::size_t digits = end;
  while (end < text_.size() && is_digit(text_[end])) ++end;
  if (end == digits) return fail("missing integer exponent after '^'");
  const char* first = text_.data() + pos_ + (text_[pos_] == '+' ? 1 : 0);
  const auto r = std::from_chars(first, text_.data() + end, exponent);
  if (r.ec != std::errc{} || exponent > max_exponent || exponent < -max_exponent) {
    return fail(fmt::format("exponent out of range (at most {} in magnitude)", max_exponent));
  }
  if (exponent == 0) return fail("exponent 0 is not allowed");
  pos_ = end;
  return true;
}

}  // namespace

std::string Dimension::str() const {
  const std::string s = exponent_form(*this, " ");
  return s.empty() ? "1" : s;
}

std::string Dimension::name() const {
  if (const NamedDimension* n = find_named(*this)) return std::string(n->name);
  return str();
}

std::string si_unit(const Dimension& d) {
  if (const NamedDimension* n = find_named(d)) return std::string(n->unit);
  return exponent_form(d, "*");
}

std::string describe(const Dimension& d) {
  if (d == dimensionless) return "a dimensionless number";
  const NamedDimension* n = find_named(d);
  if (n == nullptr) return fmt::format("a quantity [{}]", d.str());
  const bool vowel = std::string_view("aeiou").find(n->name.front()) != std::string_view::npos;
  return fmt::format("{} {} [{}]", vowel ? "an" : "a", n->name, d.str());
}

ParseResult parse_quantity(std::string_view text) { return QuantityParser(text).parse(); }

std::optional<double> parse_as(std::string_view text, const Dimension& expected,
                               std::string& error) {
  const ParseResult r = parse_quantity(text);
  if (!r.quantity) {
    error = r.error;
    return std::nullopt;
  }
  if (r.quantity->dimension != expected) {
    error = fmt::format("expected {}, got {} in {}", describe(expected),
                        describe(r.quantity->dimension), quoted(text));
    return std::nullopt;
  }
  return r.quantity->value;
}

std::optional<double> parse_number(std::string_view text, std::string& error) {
  const std::string_view t = trim(text);
  if (t.empty()) {
    error = "empty value: expected a number";
    return std::nullopt;
  }
  const NumberToken number = scan_number(t);
  if (number.length == 0) {
    error = fmt::format("expected a number in {}", quoted(t));
    return std::nullopt;
  }
  if (number.length != t.size()) {
    error = fmt::format("expected a plain number (no unit) in {}", quoted(t));
    return std::nullopt;
  }
  const auto value =
      number.exponent_overflow ? std::nullopt : to_double(number.mantissa, number.exponent);
  if (!value) error = fmt::format("number out of range in {}", quoted(t));
  return value;
}

}  // namespace p2f::units
