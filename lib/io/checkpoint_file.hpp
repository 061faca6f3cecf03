#pragma once
/// \file Checkpoint files: the complete DEM engine state (dem::EngineSnapshot) plus what the
/// loop around the engine needs to resume (CheckpointExtras), so that a restarted run continues
/// bit for bit (docs/ARCHITECTURE.md "Checkpoints").
///
/// HDF5 layout (float64 and int64 little-endian; every numeric dataset has a string attribute
/// `units`, "1" when dimensionless; N spheres, M sphere-sphere slots, W sphere-wall slots; the
/// groups and names mirror the fields of dem::EngineSnapshot):
///   /spheres        id (N) int64, next_id () int64, position (N,3) [m], velocity (N,3) [m/s],
///                   angular_velocity (N,3) [rad/s], force (N,3) [N], torque (N,3) [N*m],
///                   external_force (N,3) [N], radius (N) [m], mass (N) [kg],
///                   inertia (N) [kg*m^2]; in the engine's internal order
///   /material       density () [kg/m^3], young_modulus () [Pa], stiffness_ratio () [1],
///                   friction_angle () [rad] (the current one)
///   /params         time_step () [s], time_step_safety () [1], damping () [1],
///                   gravity (3) [m/s^2], verlet_margin () [1], contact_law () string,
///                   threads () int64, check_interval () int64, max_overlap_ratio () [1]
///   /wall_params    mode (6) int64 (0 fixed, 1 velocity, 2 stress), velocity (6) [m/s],
///                   target_stress (6) [Pa], servo_gain (6) [1], max_velocity (6) [m/s],
///                   friction_angle () [rad]; walls in the order x_min, x_max, ..., z_max
///   /walls          box_lo (3) [m], box_hi (3) [m], velocity (6) [m/s], force (6) [N],
///                   stiffness (6) [N/m], displacement (6) [m], external_force (6) [N]
///   /pairs          first (M), second (M) int64, shear (M,3) [N], normal (M,3) [1],
///                   overlap (M) [m], stiffness (M) [N/m], force (M,3) [N], moment (M,3) [N],
///                   first_start (N+1), second_start (N+1), by_second (M) int64
///   /wall_contacts  particle (W), wall (W) int64, shear (W,3) [N], overlap (W) [m],
///                   stiffness (W) [N/m], force (W,3) [N], moment (W,3) [N],
///                   particle_start (N+1) int64
///   /broad_phase    n_levels (), n_cells (), n_candidates () int64
///   /verlet         reference_position (N,3) [m], reference_radius (N) [m],
///                   reference_box_lo (3), reference_box_hi (3) [m], max_travel () [m],
///                   margin () [m], min_radius () [m], needs_rebuild () int64 (0 or 1)
///   /energy         initial, initial_potential, work_in, step_kinetic, step_potential () [J]
///   /state          time_step () [s], time () [s], step_count (), n_rebuilds (),
///                   warned_time_step () int64 (0 or 1), drag_rate () [1/s]
///   /extras/reals/<name>     (k) float64, units "unspecified"
///   /extras/integers/<name>  (k) int64, units "unspecified"
///   /extras/strings/<name>   () string, units "unspecified"
///   /metadata       provenance + resolved_config (see metadata.hpp), kind "checkpoint"
/// Root attributes: format = "pore2field-checkpoint", format_version = 1 (int64).
///
/// Doubles are stored as they are, so a round trip is bit-exact.

#include "dem/engine_snapshot.hpp"
#include "io/metadata.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace p2f::io {

/// What the loop around the engine stores beside it (output counters, RNG state, the resolved
/// stage, the fluid's state, ...). Names must be non-empty, not ".", without '/'; strings must
/// not contain NUL characters. Stored and read back exactly.
struct CheckpointExtras {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> integers;
  std::map<std::string, std::string> strings;
};

/// Everything a checkpoint file holds.
struct CheckpointData {
  dem::EngineSnapshot snapshot;  ///< Pass to dem::DemEngine::restore().
  CheckpointExtras extras;
  FileMetadata metadata;         ///< kind "checkpoint".
};

/// Writes `snapshot`, `extras` and `meta` atomically to `path` (an existing file survives until
/// the new one is complete; `meta.kind` is set to "checkpoint"). InputError naming `path` and
/// the first broken rule when the snapshot is inconsistent (dem::EngineSnapshot::validate());
/// RunError when an extras name or string breaks the rules above or
/// HDF5 fails.
void write_checkpoint(const std::string& path, const dem::EngineSnapshot& snapshot,
                      const CheckpointExtras& extras, const FileMetadata& meta);

/// Reads a file written by write_checkpoint(). InputError naming the file and the item when it
/// is not a pore2field checkpoint: missing file, not HDF5, no or another `format` ("x.h5:
/// /@format = pore2field-packing (must be \"pore2field-checkpoint\")"), a missing dataset
/// ("x.h5: '/pairs/shear' (missing dataset)"), a wrong type or shape, an index out of range, or
/// a snapshot that breaks a rule of dem::EngineSnapshot::validate() ("x.h5: pairs.by_second[0]
/// = ...").
CheckpointData read_checkpoint(const std::string& path);

}  // namespace p2f::io
