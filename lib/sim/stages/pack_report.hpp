#pragma once
/// \file The pack stage's report (private to lib/sim): the packing and what the packer did.

#include "packing/packer.hpp"
#include "particles/packing.hpp"

#include <string>

namespace p2f::sim::stage {

/// Table of a packing's counts, box, porosity and size statistics.
std::string packing_summary(const particles::Packing& packing);

/// Table of what the packer did: growth factor, friction, stress, stability, steps, speed.
std::string pack_report(const packing::PackResult& result, const particles::Packing& cloud);

}  // namespace p2f::sim::stage
