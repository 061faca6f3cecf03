#pragma once
/// \file Particle size distributions (PSD) and their sampling for a finite number of spheres.

#include "core/types.hpp"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace p2f::particles {

/// Which family of size distribution.
enum class PsdKind { monodisperse, bidisperse, sieve };

/// Parameters of a particle size distribution (YAML section `psd`).
struct PsdParams {
  PsdKind kind = PsdKind::monodisperse;
  /// Sphere diameter for `monodisperse` [m].
  Real diameter = 1e-3;
  /// Fine mass ratio M = m_fine / (m_fine + m_coarse) for `bidisperse` [-], in [0, 1].
  Real fine_mass_ratio = 0.3;
  /// Diameter range of the fine class, uniform within it [m] (paper: 0.50-0.63 mm).
  Real fine_diameter_min = 0.50e-3;
  Real fine_diameter_max = 0.63e-3;
  /// Diameter range of the coarse class, uniform within it [m] (paper: 2.80-3.15 mm).
  Real coarse_diameter_min = 2.80e-3;
  Real coarse_diameter_max = 3.15e-3;
  /// Sieve curve for `sieve`: diameters [m] (strictly increasing) and cumulative mass fraction
  /// passing [-] (non-decreasing, last value 1).
  std::vector<Real> sieve_diameters;
  std::vector<Real> sieve_passing;

  /// Throws InputError (without location) naming the first rule broken.
  void validate() const;
};

/// Name of a PSD kind as written in YAML ("monodisperse", "bidisperse", "sieve").
std::string to_string(PsdKind kind);

/// Draws `n` diameters [m] from the distribution such that the mass fractions are met as
/// closely as a finite sample allows: for `bidisperse` the number of fine spheres is chosen so
/// that the sample's fine mass ratio is nearest to M; for `sieve`, spheres are allotted to the
/// sieve intervals by mass and drawn uniformly in diameter within each interval.
/// Deterministic for a given generator state. Sorted in no particular order (shuffled).
std::vector<Real> sample_diameters(const PsdParams& psd, std::size_t n, std::mt19937_64& rng);

/// Mass fraction of the spheres with diameter below `d` [-].
Real mass_fraction_finer(const std::vector<Real>& diameters, Real d);

}  // namespace p2f::particles
