#!/usr/bin/env bash
# The periodic cell's full tensor against the walled permeameter: `perm --tensor` on a periodic
# packing (one factorisation or AMG setup, three solves) against `perm --axis z` and
# `perm --axis all` on a walled packing of the same size, interleaved, REPEAT runs each, every
# phase and the whole process timed, peak memory. The periodic packings are the packer's
# (benchmarks/study/run.sh fig9p: M = 0.5, porosity 0.315), the largest ones tiled 2^3 from them
# (the same medium in a larger cell: honest for timing, not a new random sample). The walled
# packing is the study's walled one of the same N and seed (run.sh fig9) when it exists
# (walled_source "packer"), else the periodic spheres in a walled box ("same spheres": spheres
# cross its walls, which a packed sample's do not, so its geometry phase is not representative).
#   benchmarks/perm/periodic.sh [case...]    a case is N (a packing of the study) or N:k (tiled k^3)
#   default: 5000 10000 20000 10000:2 20000:2
# Environment: P2F (default build/apps/pore2field/pore2field), STUDY (build/study_runs), OUT
#   (benchmarks/results), REPEAT (3). Writes $OUT/perm_periodic.csv (one row per run); plot with
#   /usr/bin/python3 scripts/plot_perm_periodic.py $OUT/perm_periodic.csv docs/perm_periodic.png
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
root=$(cd "$(dirname "$0")/../.." && pwd)
p2f=$(realpath "${P2F:-$root/build/apps/pore2field/pore2field}")
study=${STUDY:-$root/build/study_runs}
out=${OUT:-$root/benchmarks/results}
repeat=${REPEAT:-3}
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(5000 10000 20000 10000:2 20000:2)
work=$out/packings/periodic
mkdir -p "$work"
csv=$out/perm_periodic.csv
echo "case,n,mode,walled_source,run,process_s,perm_s,triangulate_s,geometry_s,assemble_s,analyse_s,factorise_s,solve_s,fluxes_s,peak_mb,n_cells,solver,K_zz,mass_balance,asymmetry" > "$csv"
for c in "${cases[@]}"; do
  n=${c%%:*}; k=1; [ "$c" != "$n" ] && k=${c##*:}
  src=$study/fig9p_${n}_s1.h5
  [ -f "$src" ] || { echo "periodic.sh: no $src (run benchmarks/study/run.sh fig9p first)" >&2; exit 1; }
  per=$work/p_${n}_k$k.txt; wal=$work/w_${n}_k$k.txt
  [ -f "$per" ] || /usr/bin/python3 "$root/benchmarks/perm/tile_periodic.py" "$src" "$k" "$per"
  [ -f "$wal" ] || /usr/bin/python3 "$root/benchmarks/perm/tile_periodic.py" "$src" "$k" "$wal" --walled
  source_kind="same spheres"
  if [ "$k" = 1 ] && [ -f "$study/fig9_${n}_s1.h5" ]; then wal=$study/fig9_${n}_s1.h5; source_kind=packer; fi
  for run in $(seq 1 "$repeat"); do
    for mode in periodic_tensor walled_axis walled_all_axes; do
      case $mode in
        periodic_tensor) args=("$per" --tensor) ;;
        walled_axis) args=("$wal" --axis z) ;;
        walled_all_axes) args=("$wal" --axis all) ;;
      esac
      t=$( { /usr/bin/time -f "%e %M" "$p2f" -q perm "${args[@]}" --json > "$work/last.json"; } 2>&1 | tail -1)
      /usr/bin/python3 - "$c" "$mode" "$source_kind" "$run" "$t" "$work/last.json" >> "$csv" <<'PY'
import json, sys
case, mode, source, run, t, path = sys.argv[1:]
wall, rss_kb = t.split()
j = json.load(open(path))
T = j['times']
ph = lambda k: T.get(k, 0.0)
axis = [a for a in j['axes'] if a['axis'] in (2, 'z')][0]
asym = j.get('tensor', {}).get('asymmetry', 0.0) if mode == 'periodic_tensor' else 0.0
perm_s = sum(v for k, v in T.items() if k != 'read')
print(f"{case},{j['n_spheres']},{mode},{source},{run},{wall},{perm_s:.4f},{ph('triangulate'):.4f},{ph('geometry'):.4f},"
      f"{ph('assemble'):.4f},{ph('analyse'):.4f},{ph('factorise'):.4f},{ph('solve'):.4f},{ph('fluxes'):.4f},"
      f"{int(rss_kb) / 1024:.1f},{j['n_cells']},{axis['solver']},{axis['K']:.6e},{axis['mass_balance']:.2e},{asym:.2e}")
PY
      tail -1 "$csv"
    done
  done
done
