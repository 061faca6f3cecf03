#pragma once
/// \file The parts of `perm`'s report that every model (pfv, lbm) prints alike, as text and JSON.

#include "core/timer.hpp"
#include "pfv/permeability.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace p2f::app {

using pfv::estimates_text;

inline constexpr const char* axis_name[3] = {"x", "y", "z"};

/// "read 0.004 s, voxelise 0.016 s, ...".
inline std::string times_text(double read_s, const PhaseTimes& times) {
  std::string out = fmt::format("read {:.3f} s", read_s);
  for (const auto& [name, s] : times.phases()) out += fmt::format(", {} {:.3f} s", name, s);
  return out;
}

/// porosity, d_star, d10, sauter_diameter of the packing.
inline void put_packing_measures(nlohmann::json& j, const pfv::PackingMeasures& m) {
  j["porosity"] = m.porosity;
  j["d_star"] = m.d_star;
  j["d10"] = m.d10;
  j["sauter_diameter"] = m.sauter_diameter;
}

/// axis, K, K_star, hydraulic_conductivity, Q_in, Q_out, mass_balance of one axis.
inline nlohmann::json axis_json(int axis, double K, double K_star, double conductivity, double q_in, double q_out,
                                double mass_balance) {
  return {{"axis", axis_name[axis]}, {"K", K},         {"K_star", K_star}, {"hydraulic_conductivity", conductivity},
          {"Q_in", q_in},            {"Q_out", q_out}, {"mass_balance", mass_balance}};
}

/// estimates, times (read and each phase) and peak_memory_bytes.
inline void put_estimates_and_times(nlohmann::json& j, const std::vector<pfv::Estimate>& estimates, double read_s,
                                    const PhaseTimes& times) {
  for (const auto& e : estimates) j["estimates"][e.name] = {{"K", e.K}, {"K_star", e.K_star}};
  j["times"]["read"] = read_s;
  for (const auto& [name, s] : times.phases()) j["times"][name] = s;
  j["peak_memory_bytes"] = peak_memory_bytes();
}

}  // namespace p2f::app
