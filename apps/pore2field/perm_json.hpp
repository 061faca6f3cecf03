#pragma once
/// \file The JSON fields `perm --json` prints alike for every model (pfv, lbm).

#include "pfv/permeability.hpp"

#include <nlohmann/json.hpp>

namespace p2f::app {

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
  constexpr const char* name[3] = {"x", "y", "z"};
  return {{"axis", name[axis]}, {"K", K},         {"K_star", K_star},           {"hydraulic_conductivity", conductivity},
          {"Q_in", q_in},       {"Q_out", q_out}, {"mass_balance", mass_balance}};
}

}  // namespace p2f::app
