#!/usr/bin/env bash
# Cost of a coupled DEM-PFV step against a dry DEM step, split into DEM, pore volume rates,
# pressure solve, fluid forces and the (re)mesh, on the dense monodisperse packings of
# benchmarks/dem (5 000 and 50 000 made by `bench_dem make mono N`, 200 000 tiled from the
# 100 000 one by tile_packing.py). Water (1e-3 Pa s), drained top face, CHOLMOD (one
# factorisation per mesh, one back-substitution per solve), the solve every step (1) and with
# the automatic interval (0).
#   benchmarks/coupled/run.sh [sizes...]        default: 5000 50000 200000
# Environment: BUILD (default build), OUT (default benchmarks/results), THREADS ("1 2"),
#   INTERVALS ("1 0"), STEPS_<n> (timed steps per run; defaults below).
# Appends one line per run to $OUT/coupled.csv (columns: bench_coupled.cpp's header). Run
# nothing else meanwhile: the timings are wall-clock.
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/benchmarks/results}
packings=$out/packings
bench=$build/benchmarks/coupled/bench_coupled
[ -x "$bench" ] || { echo "build bench_coupled first ($bench missing)"; exit 1; }
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(5000 50000 200000)
csv=$out/coupled.csv
header="n,threads,solve_interval,steps,cells,dry_ms,coupled_ms,dem_ms,volume_rates_ms,solve_ms,forces_ms,first_mesh_s,remeshes,remesh_s,ratio,dt_dry,dt_coupled,drag_rate"
[ -s "$csv" ] || echo "$header" > "$csv"
for n in "${sizes[@]}"; do
  packing=$packings/dem_mono_$n.txt
  if [ ! -s "$packing" ]; then
    if [ "$n" = 200000 ]; then
      /usr/bin/python3 "$root/benchmarks/coupled/tile_packing.py" "$packings/dem_mono_100000.txt" "$packing"
    else
      "$build/benchmarks/dem/bench_dem" make mono "$n" "$packing" 1 >> "$out/dem_make.csv"
    fi
  fi
  default_steps=$(( n <= 5000 ? 400 : (n <= 50000 ? 100 : 30) ))
  var=STEPS_$n
  steps=${!var:-$default_steps}
  for t in ${THREADS:-1 2}; do
    for k in ${INTERVALS:-1 0}; do
      echo "n=$n threads=$t solve_interval=$k steps=$steps" >&2
      "$bench" "$packing" "$steps" "$t" 1e-3 "$k" | tee -a "$csv"
    done
  done
done
