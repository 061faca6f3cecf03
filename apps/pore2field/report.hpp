#pragma once
/// \file Human-readable summaries printed by the subcommands.

#include "particles/packing.hpp"

#include <string>

namespace p2f::app {

/// Table of a packing's counts, box, porosity and size statistics.
std::string packing_summary(const particles::Packing& packing);

}  // namespace p2f::app
