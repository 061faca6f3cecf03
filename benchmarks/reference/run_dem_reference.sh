#!/usr/bin/env bash
# Runs one case of the DEM throughput reference (LIGGGHTS or Yade) and appends a row to a CSV:
#   benchmarks/reference/run_dem_reference.sh liggghts|yade KIND N THREADS STEPS
# on $PACKINGS/${PREFIX}KIND_N.txt (default benchmarks/results/packings/dem_KIND_N.txt, as written
# by benchmarks/dem/run.sh; PREFIX= for benchmarks/perm/run.sh's packings). Contact law: E
# (default 1e7 Pa), time step DT (default 1e-7 s; benchmarks/dem/run.sh passes pore2field's).
# Row appended to $CSV (default
# benchmarks/results/dem_reference.csv), header written when the file is new:
#   code,kind,n,threads,steps,loop_s,particle_steps_per_s,notes
# notes: the sphere-sphere contacts per sphere each code sees before and after the timed loop.
# The run's full output is kept in $LOGS/<code>_<kind>_<n>_<threads>.log (default /tmp).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
code=${1:?usage: run_dem_reference.sh liggghts|yade KIND N THREADS STEPS}
kind=$2 n=$3 threads=$4 steps=$5
packing=${PACKINGS:-$root/benchmarks/results/packings}/${PREFIX-dem_}${kind}_${n}.txt
export E=${E:-1e7} DT=${DT:-1e-7}
csv=${CSV:-$root/benchmarks/results/dem_reference.csv}
log=${LOGS:-/tmp}/${code}_${kind}_${n}_${threads}.log
[ -r "$packing" ] || { echo "missing $packing" >&2; exit 1; }
[ -s "$csv" ] || echo "code,kind,n,threads,steps,loop_s,particle_steps_per_s,notes" > "$csv"
case $code in
  liggghts)
    "$here/liggghts_dem.sh" "$packing" "$steps" "$threads" > "$log" 2>&1 || { tail "$log" >&2; exit 1; }
    line=$(grep '^liggghts_dem ' "$log")
    zs=$(awk '/^liggghts_dem_contacts/ { z[++k] = $7 } END { printf "%s -> %s", z[2], z[k] }' "$log")
    notes="LIGGGHTS 3.8.0 hooke/stiffness+tangential history, e=${E_RESTITUTION:-0.99} viscous damping; E=$E dt=$DT; $threads MPI ranks; Z(sphere-sphere) $zs; neighbour list builds $(grep 'Neighbor list builds' "$log" | tail -1 | awk '{print $NF}')"
    ;;
  yade)
    yade -j "$threads" -n -x "$here/yade_dem.py" "$packing" "$steps" 50 "$DT" "$E" > "$log" 2>&1 || { tail "$log" >&2; exit 1; }
    line=$(grep '^yade_dem ' "$log")
    zs=$(awk '/^yade_dem_contacts/ { z[++k] = $0; sub(/.*Z\(sphere-sphere\) /, "", z[k]); sub(/ .*/, "", z[k]) } END { printf "%s -> %s", z[1], z[k] }' "$log")
    notes="Yade 2023.02a CundallStrack, Cundall damping 0.2; E=$E dt=$DT; OpenMP -j $threads; Z(sphere-sphere) $zs; collider runs $(awk '/^yade_dem_collider/ { print $3 }' "$log")"
    ;;
  *) echo "code must be liggghts or yade" >&2; exit 1 ;;
esac
read -r _ nn ss _ loop rate <<<"$line"
echo "$code,$kind,$nn,$threads,$ss,$loop,$rate,\"$notes\"" | tee -a "$csv"
