#include "core/units.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace p2f::units;
namespace units = p2f::units;

namespace {

Quantity parse_ok(std::string_view text) {
  const ParseResult r = parse_quantity(text);
  INFO("text: '" << text << "' error: " << r.error);
  REQUIRE(r.quantity.has_value());
  CHECK(r.error.empty());
  return *r.quantity;
}

std::string parse_error(std::string_view text) {
  const ParseResult r = parse_quantity(text);
  INFO("text: '" << text << "'");
  REQUIRE_FALSE(r.quantity.has_value());
  REQUIRE_FALSE(r.error.empty());
  return r.error;
}

}  // namespace

TEST_CASE("core: a bare number is taken in SI and is dimensionless", "[core][units]") {
  const Quantity q = parse_ok("2.5");
  CHECK(q.value == 2.5);
  CHECK(q.dimension == dimensionless);
  CHECK(parse_ok("-3").value == -3.0);
  CHECK(parse_ok("+4").value == 4.0);
  CHECK(parse_ok(".5").value == 0.5);
  CHECK(parse_ok("5.").value == 5.0);
  CHECK(parse_ok("1e-3").value == 1e-3);
  CHECK(parse_ok("1E+3").value == 1e3);
  CHECK(parse_ok("  7  ").value == 7.0);
  CHECK(parse_ok("0").value == 0.0);
}

TEST_CASE("core: every unit symbol of the table converts to SI", "[core][units]") {
  struct Row {
    const char* text;
    double si;
    Dimension dimension;
  };
  const Row rows[] = {
      {"1 m", 1.0, length},
      {"1 g", 1e-3, mass},
      {"1 s", 1.0, units::time},
      {"1 min", 60.0, units::time},
      {"1 h", 3600.0, units::time},
      {"1 Hz", 1.0, frequency},
      {"1 N", 1.0, force},
      {"1 Pa", 1.0, pressure},
      {"1 J", 1.0, Dimension{{2, 1, -2}}},
      {"1 bar", 1e5, pressure},
      {"1 P", 0.1, viscosity},
      {"1 L", 1e-3, volume},
      {"1 darcy", 9.869233e-13, area},
      {"1 rad", 1.0, dimensionless},
      {"180 deg", std::numbers::pi, dimensionless},
  };
  for (const Row& row : rows) {
    INFO(row.text);
    const Quantity q = parse_ok(row.text);
    CHECK(q.value == Approx(row.si).epsilon(1e-15));
    CHECK(q.dimension == row.dimension);
  }
}

TEST_CASE("core: SI prefixes scale by their power of ten", "[core][units]") {
  CHECK(parse_ok("1 Gm").value == 1e9);
  CHECK(parse_ok("1 Mm").value == 1e6);
  CHECK(parse_ok("1 km").value == 1e3);
  CHECK(parse_ok("1 hm").value == 1e2);
  CHECK(parse_ok("1 cm").value == 1e-2);
  CHECK(parse_ok("1 mm").value == 1e-3);
  CHECK(parse_ok("1 um").value == 1e-6);
  CHECK(parse_ok("1 \xC2\xB5m").value == 1e-6);  // micro sign
  CHECK(parse_ok("1 \xCE\xBCm").value == 1e-6);  // Greek mu
  CHECK(parse_ok("1 nm").value == 1e-9);
  CHECK(parse_ok("1 pm").value == 1e-12);
  CHECK(parse_ok("2 kg").value == 2.0);
  CHECK(parse_ok("1 kPa").value == 1e3);
  CHECK(parse_ok("2 MPa").value == 2e6);
  CHECK(parse_ok("1 GPa").value == 1e9);
  CHECK(parse_ok("1 hPa").value == 1e2);
  CHECK(parse_ok("1 mbar").value == 1e2);
  CHECK(parse_ok("1 ms").value == 1e-3);
  CHECK(parse_ok("1 mL").value == 1e-6);
  CHECK(parse_ok("1 kN").value == 1e3);
  CHECK(parse_ok("1 mdarcy").value == Approx(9.869233e-16).epsilon(1e-15));
}

TEST_CASE("core: an exact symbol wins over prefix plus symbol", "[core][units]") {
  CHECK(parse_ok("1 m").dimension == length);     // metre, not milli-nothing
  CHECK(parse_ok("1 min").value == 60.0);         // minute, not milli-inch
  CHECK(parse_ok("1 h").value == 3600.0);         // hour, not hecto-nothing
  CHECK(parse_ok("1 Pa").dimension == pressure);  // pascal, not poise-a
  const Quantity mpa = parse_ok("1 mPa");
  CHECK(mpa.value == 1e-3);
  CHECK(mpa.dimension == pressure);
  const Quantity cp = parse_ok("1 cP");
  CHECK(cp.value == 1e-3);
  CHECK(cp.dimension == viscosity);
}

TEST_CASE("core: decimal prefixes convert with a single rounding", "[core][units]") {
  // Exactly the same double as the literal in SI: tests may compare with ==.
  CHECK(parse_ok("0.63 mm").value == 0.63e-3);
  CHECK(parse_ok("0.5 mm").value == 5e-4);
  CHECK(parse_ok("3.15 mm").value == 3.15e-3);
  CHECK(parse_ok("2.8e-1 cm").value == 2.8e-3);
  CHECK(parse_ok("1 cP").value == 1e-3);
  CHECK(parse_ok("1000 kg/m^3").value == 1000.0);
  CHECK(parse_ok("2.65 g/cm^3").value == 2650.0);
}

TEST_CASE("core: unit expressions combine factors left to right", "[core][units]") {
  const Quantity rho = parse_ok("2650 kg/m^3");
  CHECK(rho.value == 2650.0);
  CHECK(rho.dimension == density);
  const Quantity g = parse_ok("9.81 m/s^2");
  CHECK(g.value == 9.81);
  CHECK(g.dimension == acceleration);
  const Quantity mu = parse_ok("1e-3 Pa*s");
  CHECK(mu.value == 1e-3);
  CHECK(mu.dimension == viscosity);
  const Quantity mpas = parse_ok("1 mPa*s");
  CHECK(mpas.value == 1e-3);
  CHECK(mpas.dimension == viscosity);
  const Quantity rate = parse_ok("10 1/s");
  CHECK(rate.value == 10.0);
  CHECK(rate.dimension == frequency);
  const Quantity k = parse_ok("1e5 N/m");
  CHECK(k.dimension == stiffness);
  const Quantity q = parse_ok("1 L/min");
  CHECK(q.value == Approx(1e-3 / 60.0).epsilon(1e-15));
  CHECK(q.dimension == flow_rate);
  // `/` applies to the next factor only: kg/m*s = kg s / m.
  CHECK(parse_ok("1 kg/m*s").dimension == Dimension{{-1, 1, 1}});
  CHECK(parse_ok("1 Pa * s").dimension == viscosity);
  CHECK(parse_ok("3mm").value == 3e-3);
}

TEST_CASE("core: exponents apply to the prefixed unit and may be negative", "[core][units]") {
  const Quantity v = parse_ok("1 cm^3");
  CHECK(v.value == 1e-6);
  CHECK(v.dimension == volume);
  const Quantity a = parse_ok("2 mm^2");
  CHECK(a.value == 2e-6);
  CHECK(a.dimension == area);
  const Quantity f = parse_ok("5 s^-1");
  CHECK(f.value == 5.0);
  CHECK(f.dimension == frequency);
  CHECK(parse_ok("1 m^+2").dimension == area);
  CHECK(parse_ok("1 km^-1").value == 1e-3);
  CHECK(parse_ok("1 um^2").value == 1e-12);
}

TEST_CASE("core: malformed quantities are rejected with the reason", "[core][units]") {
  CHECK(parse_error("") == "empty value: expected a number");
  CHECK(parse_error("   ") == "empty value: expected a number");
  CHECK(parse_error("abc") == "expected a number in 'abc'");
  CHECK(parse_error("nan") == "expected a number in 'nan'");
  CHECK(parse_error("inf") == "expected a number in 'inf'");
  CHECK(parse_error("-inf") == "expected a number in '-inf'");
  CHECK(parse_error(".inf") == "expected a number in '.inf'");
  CHECK(parse_error("1e400") == "number out of range in '1e400'");
  CHECK(parse_error("1e-400") == "number out of range in '1e-400'");
  CHECK(parse_error("1e99999999999999999999") == "number out of range in '1e99999999999999999999'");
  CHECK(parse_error("3 kgg") == "unknown unit 'kgg' in '3 kgg'");
  CHECK(parse_error("1 mmm") == "unknown unit 'mmm' in '1 mmm'");
  CHECK(parse_error("1 mh") == "unknown unit 'mh' in '1 mh'");  // hours take no prefix
  CHECK(parse_error("1 m^") == "missing integer exponent after '^' in '1 m^'");
  CHECK(parse_error("1 m^x") == "missing integer exponent after '^' in '1 m^x'");
  CHECK(parse_error("1 m^0") == "exponent 0 is not allowed in '1 m^0'");
  CHECK(parse_error("1 m^99") == "exponent out of range (at most 12 in magnitude) in '1 m^99'");
  CHECK(parse_error("1 m3") == "write exponents with '^' (e.g. 'm^3') in '1 m3'");
  CHECK(parse_error("1 /s") == "a unit must come before '/' (write '5 1/s', not '5/s') in '1 /s'");
  CHECK(parse_error("5/s") == "a unit must come before '/' (write '5 1/s', not '5/s') in '5/s'");
  CHECK(parse_error("1 kg m") == "join unit factors with '*' or '/' in '1 kg m'");
  CHECK(parse_error("1 kg/") == "missing unit after the operator in '1 kg/'");
  CHECK(parse_error("1 kg*/m") == "unexpected '/' where a unit was expected in '1 kg*/m'");
  CHECK(parse_error("1 m!") == "unexpected '!' in '1 m!'");
  CHECK(parse_error("0x10") == "unknown unit 'x' in '0x10'");
  CHECK(parse_error("5 1") ==
        "a unit expression may start with '1' only before '/' (as in '1/s') in '5 1'");
  CHECK(parse_error("1 2") == "unexpected '2' where a unit was expected in '1 2'");
  CHECK(parse_error("1e300 Gm^12") == "value out of range after unit conversion in '1e300 Gm^12'");
  CHECK(parse_error("1e-300 pm^12") ==
        "value out of range after unit conversion in '1e-300 pm^12'");
  CHECK(parse_error("1 m^-2147483648") ==
        "exponent out of range (at most 12 in magnitude) in '1 m^-2147483648'");
  CHECK(parse_error("1e-9223372036854775808") == "number out of range in '1e-9223372036854775808'");
  CHECK(parse_error("1 %") == "unexpected '%' where a unit was expected in '1 %'");
  // A product of factors keeps the same bound as one exponent, so what is accepted can be
  // written back in SI and read again (a fuzzer found "6 P*P*...*Pa" accepted as kg^28).
  CHECK(parse_error("1 m^12*m") ==
        "the unit's dimension m^13 has an exponent above 12 in magnitude in '1 m^12*m'");
  CHECK(parse_quantity("1 m^12*m/m").quantity.has_value() == false);
  CHECK(parse_quantity("1 m^6*m^6").quantity->dimension.exponent[0] == 12);
}

TEST_CASE("core: the sign of zero is kept", "[core][units]") {
  CHECK(std::signbit(parse_ok("-0").value));
  CHECK(std::signbit(parse_ok("-0 mm").value));
  CHECK_FALSE(std::signbit(parse_ok("0 mm").value));
}

TEST_CASE("core: long inputs are cut in error messages", "[core][units]") {
  const std::string text = "1 " + std::string(200, 'q');
  const std::string error = parse_error(text);
  CHECK(error.size() < 120);
  CHECK(error.find("...'") != std::string::npos);
}

TEST_CASE("core: parse_as checks the dimension and names both", "[core][units]") {
  std::string error;
  CHECK(parse_as("0.5 mm", length, error) == 5e-4);
  CHECK(error.empty());
  CHECK_FALSE(parse_as("3 kg", length, error).has_value());
  CHECK(error == "expected a length [m], got a mass [kg] in '3 kg'");
  CHECK_FALSE(parse_as("3 kg", pressure, error).has_value());
  CHECK(error == "expected a pressure [kg m^-1 s^-2], got a mass [kg] in '3 kg'");
  CHECK_FALSE(parse_as("3", acceleration, error).has_value());
  CHECK(error == "expected an acceleration [m s^-2], got a dimensionless number in '3'");
  CHECK_FALSE(parse_as("3 kg/m^2", length, error).has_value());
  CHECK(error == "expected a length [m], got a quantity [kg m^-2] in '3 kg/m^2'");
  CHECK_FALSE(parse_as("3 kgg", length, error).has_value());
  CHECK(error == "unknown unit 'kgg' in '3 kgg'");
}

TEST_CASE("core: parse_number accepts only a plain number", "[core][units]") {
  std::string error;
  CHECK(parse_number("0.3", error) == 0.3);
  CHECK(parse_number(" -2e3 ", error) == -2000.0);
  CHECK_FALSE(parse_number("3 mm", error).has_value());
  CHECK(error == "expected a plain number (no unit) in '3 mm'");
  CHECK_FALSE(parse_number("nan", error).has_value());
  CHECK(error == "expected a number in 'nan'");
  CHECK_FALSE(parse_number("1e999", error).has_value());
  CHECK(error == "number out of range in '1e999'");
  CHECK_FALSE(parse_number("", error).has_value());
  CHECK(error == "empty value: expected a number");
}

TEST_CASE("core: dimensions have names and SI units", "[core][units]") {
  struct Row {
    Dimension d;
    const char* name;
    const char* unit;
    const char* str;
  };
  const Row rows[] = {
      {dimensionless, "dimensionless", "", "1"},
      {length, "length", "m", "m"},
      {area, "area", "m^2", "m^2"},
      {volume, "volume", "m^3", "m^3"},
      {mass, "mass", "kg", "kg"},
      {units::time, "time", "s", "s"},
      {frequency, "frequency", "1/s", "s^-1"},
      {velocity, "velocity", "m/s", "m s^-1"},
      {acceleration, "acceleration", "m/s^2", "m s^-2"},
      {force, "force", "N", "kg m s^-2"},
      {pressure, "pressure", "Pa", "kg m^-1 s^-2"},
      {density, "density", "kg/m^3", "kg m^-3"},
      {viscosity, "viscosity", "Pa*s", "kg m^-1 s^-1"},
      {stiffness, "stiffness", "N/m", "kg s^-2"},
      {flow_rate, "flow rate", "m^3/s", "m^3 s^-1"},
      {Dimension{{1, 1, 0}}, "kg m", "kg*m", "kg m"},
  };
  for (const Row& row : rows) {
    INFO(row.name);
    CHECK(row.d.name() == row.name);
    CHECK(si_unit(row.d) == row.unit);
    CHECK(row.d.str() == row.str);
  }
}

TEST_CASE("core: dimension arithmetic adds and scales exponents", "[core][units]") {
  CHECK(length * length == area);
  CHECK(length.pow(3) == volume);
  CHECK(mass / volume == density);
  CHECK(force / length == stiffness);
  CHECK(pressure * units::time == viscosity);
  CHECK(volume / units::time == flow_rate);
  CHECK(length.pow(0) == dimensionless);
}

TEST_CASE("core: si_unit of any dimension parses back to value 1 and that dimension",
          "[core][units]") {
  for (int m = -4; m <= 4; ++m) {
    for (int kg = -3; kg <= 3; ++kg) {
      for (int s = -3; s <= 3; ++s) {
        const Dimension d{{m, kg, s}};
        const Quantity q = parse_ok("1 " + si_unit(d));
        CHECK(q.value == 1.0);
        CHECK(q.dimension == d);
      }
    }
  }
}

TEST_CASE("core: a value written shortest with its SI unit round-trips exactly", "[core][units]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> exponent(-200, 200);
  const Dimension dims[] = {length, pressure, viscosity, density, dimensionless};
  for (int i = 0; i < 1000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    const Dimension& d = dims[static_cast<std::size_t>(i) % std::size(dims)];
    const Quantity q = parse_ok(fmt::format("{} {}", v, si_unit(d)));
    CHECK(q.value == v);
    CHECK(q.dimension == d);
  }
}

TEST_CASE("core: describe names the dimension with its article", "[core][units]") {
  CHECK(describe(length) == "a length [m]");
  CHECK(describe(area) == "an area [m^2]");
  CHECK(describe(dimensionless) == "a dimensionless number");
  CHECK(describe(Dimension{{0, 2, 0}}) == "a quantity [kg^2]");
}
