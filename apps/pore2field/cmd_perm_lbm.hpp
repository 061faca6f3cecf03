#pragma once
/// \file `pore2field perm --model lbm`: the lattice-Boltzmann reference (builds with Palabos only).

#include "commands.hpp"
#include "pfv/flow_params.hpp"
#include "pfv/permeability.hpp"

namespace p2f::app {

/// Runs on every MPI rank (`mpirun -np P pore2field perm ... --model lbm`); rank 0 prints and
/// writes files. `flow` and `permeameter` come from the command's scenario (its options read as
/// scenario keys), `resolved_yaml` is that scenario, stored with the fields.
int perm_lbm(const PermOptions& o, const pfv::FlowParams& flow, const pfv::PermeameterParams& permeameter,
             const std::string& resolved_yaml, const Context& ctx);

}  // namespace p2f::app
