#!/usr/bin/env bash
# DEM throughput benchmark: particle-steps per second on dense static packings (monodisperse and
# bi-disperse with the paper's size ratio ~5), pore2field at 1 and 2 threads beside LIGGGHTS
# (1 and 2 MPI ranks) and Yade (1 and 2 OpenMP threads) on the SAME packing files with the same
# linear law: K_n = 2 E R_i R_j / (R_i + R_j) (walls 2 E R_i), K_t = 0.5 K_n, friction
# tan(30 deg) between spheres, frictionless fixed walls at the packing's box, no gravity, the same
# time step (pore2field's automatic one, passed to the others) and the same Verlet criterion
# (candidate when the gap < 0.4 r_min). Damping: pore2field and Yade Cundall local damping 0.2;
# LIGGGHTS has none, it gets its hooke/stiffness viscous damping for a restitution of 0.99.
#   benchmarks/dem/run.sh [sizes...]        default: 20000 100000
# Environment:
#   BUILD (default build-bench), OUT (default benchmarks/results), KINDS ("mono bi"),
#   CODES ("p2f liggghts yade"), THREADS ("1 2"), REPEAT (timed runs per case, best kept: 2),
#   TARGET_S (aimed seconds per timed run: 20), BI_MAX (largest bi-disperse size: no limit),
#   RATE_P2F / RATE_LIGGGHTS / RATE_YADE (particle-steps/s guesses that set the step counts:
#   2e6 / 4e6 / 7e5; a 3 s calibration run, not recorded, then sets the step counts), E (1e7),
#   QUIET_IDLE / QUIET_MAX (see wait_quiet below).
# The packings are made once: $OUT/packings/dem_<kind>_<n>.txt (their generation is logged in
# $OUT/dem_make.csv). Every timed run is appended to $OUT/dem_runs.csv; $OUT/dem.csv holds the
# best run of each code/kind/n/threads (rebuilt from dem_runs.csv at the end); logs in
# $OUT/packings/logs/ (LOGS_DIR). Run nothing else meanwhile: the timings are wall-clock.
set -euo pipefail
# OpenMP threads sleep instead of spinning while they wait: on a shared or oversubscribed
# machine spinning threads steal the cores the working ones need (measured 2.7x slower on 2
# threads under load); on a quiet one sleeping costs a few microseconds per parallel region.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$root/build-bench}
out=${OUT:-$root/benchmarks/results}
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(20000 100000)
bench=$build/benchmarks/dem/bench_dem
[ -x "$bench" ] || { echo "build with -DP2F_BUILD_BENCHMARKS=ON first ($bench missing)"; exit 1; }
export E=${E:-1e7}
target_s=${TARGET_S:-20}
repeat=${REPEAT:-2}
logs=${LOGS_DIR:-$out/packings/logs}  # beside the packings: not tracked
mkdir -p "$out/packings" "$logs"
runs=$out/dem_runs.csv
[ -s "$runs" ] || echo "code,kind,n,threads,steps,seconds,particle_steps_per_s,contacts_per_sphere_start,contacts_per_sphere_end,dt,notes" > "$runs"
make_csv=$out/dem_make.csv
p2f_csv=$out/dem_p2f.csv

# The VM is shared (other builds and tests run on the same 2 vCPUs): before each run, wait (up
# to QUIET_MAX s, default 180) until the CPUs have been >= QUIET_IDLE % idle (default 85) over 2 s.
idle_pct() {
  read -r _ u1 n1 s1 i1 w1 q1 sq1 st1 _ < /proc/stat; sleep 2
  read -r _ u2 n2 s2 i2 w2 q2 sq2 st2 _ < /proc/stat
  local busy=$(( (u2 - u1) + (n2 - n1) + (s2 - s1) + (q2 - q1) + (sq2 - sq1) + (st2 - st1) ))
  local idle=$(( (i2 - i1) + (w2 - w1) ))
  echo $(( 100 * idle / (busy + idle + 1) ))
}
wait_quiet() {
  local t0=$SECONDS p
  while :; do
    p=$(idle_pct)
    if [ "$p" -ge "${QUIET_IDLE:-85}" ] || [ $((SECONDS - t0)) -ge "${QUIET_MAX:-180}" ]; then break; fi
    sleep 3
  done
  quiet="idle ${p}% before the run"
}

steps_for() {  # rate n -> steps for ~target_s seconds (multiple of 100, at least 200)
  /usr/bin/python3 -c "print(max(200, int(round($target_s * $1 / $2 / 100.0)) * 100))"
}

for kind in ${KINDS:-mono bi}; do
  for n in "${sizes[@]}"; do
    if [ "$kind" = bi ] && [ -n "${BI_MAX:-}" ] && [ "$n" -gt "$BI_MAX" ]; then
      echo "== skip bi $n (BI_MAX=$BI_MAX)" >&2; continue
    fi
    txt=$out/packings/dem_${kind}_${n}.txt
    if [ ! -s "$txt" ]; then
      echo "== make $kind $n" >&2
      [ -s "$make_csv" ] || hdr=1
      P2F_BENCH_HEADER=${hdr:-} "$bench" make "$kind" "$n" "$txt" 2> "$logs/make_${kind}_${n}.log" | grep -v '^\[' | tee -a "$make_csv"
      unset hdr
    fi
    dt=""
    for code in ${CODES:-p2f liggghts yade}; do
      rate=""
      for th in ${THREADS:-1 2}; do
        # rep 0 is a short calibration run (not recorded) that sets the step count of the
        # recorded runs to about TARGET_S seconds at this thread count.
        for rep in 0 $(seq "$repeat"); do
          log=$logs/${code}_${kind}_${n}_${th}_${rep}.log
          if [ "$rep" = 0 ] && [ -n "$rate" ]; then continue; fi   # calibrate at the first thread count only
          echo "== $code $kind $n threads $th run $rep" >&2
          if [ "$rep" = 0 ]; then
            case $code in p2f) g=${RATE_P2F:-2e6} ;; liggghts) g=${RATE_LIGGGHTS:-4e6} ;; *) g=${RATE_YADE:-7e5} ;; esac
            steps=$(/usr/bin/python3 -c "print(max(100, int(round(3.0 * $g / $n / 100.0)) * 100))")
          else
            steps=$(steps_for "$rate" "$n")
          fi
          wait_quiet
          case $code in
            p2f)
              line=$("$bench" time "$txt" "$steps" "$th" 2> "$log" | tail -1)
              IFS=, read -r k nn t s sec r z0 z1 cand rb dt_ crit unb <<<"$line"
              dt=$dt_
              row="p2f,$kind,$nn,$t,$s,$sec,$r,$z0,$z1,$dt,\"pore2field Cundall damping 0.2; E=$E; dt=$dt (0.5 x critical $crit); candidate pairs $cand; rebuilds $rb; unbalanced force at the end $unb; $quiet; run $rep\""
              if [ "$rep" != 0 ]; then
                [ -s "$p2f_csv" ] || P2F_BENCH_HEADER=1 "$bench" time "$txt" 1 1 0 2>/dev/null | head -1 > "$p2f_csv"
                echo "$line" >> "$p2f_csv"
              fi
              ;;
            liggghts|yade)
              if [ -z "$dt" ]; then  # pore2field's automatic time step for this packing
                dt=$("$bench" time "$txt" 1 1 0 2>/dev/null | awk -F, '{print $11}')
              fi
              tmp=$(mktemp)
              DT=$dt LOGS=$logs CSV=$tmp "$root/benchmarks/reference/run_dem_reference.sh" "$code" "$kind" "$n" "$th" "$steps" >/dev/null
              mv "$logs/${code}_${kind}_${n}_${th}.log" "$log"
              # tmp row: code,kind,n,threads,steps,loop_s,rate,"notes ... Z(sphere-sphere) a -> b; ..."
              row=$(/usr/bin/python3 - "$tmp" "$dt" "$rep" "$quiet" <<'EOF2'
import csv, re, sys
rows = list(csv.reader(open(sys.argv[1])))[1:]
code, kind, n, threads, steps, loop, rate, notes = rows[-1]
m = re.search(r'Z\(sphere-sphere\) ([0-9.]+) -> ([0-9.]+)', notes)
z0, z1 = (m.group(1), m.group(2)) if m else ('', '')
w = csv.writer(sys.stdout, lineterminator='')
w.writerow([code, kind, n, threads, steps, loop, rate, z0, z1, sys.argv[2], notes + '; ' + sys.argv[4] + '; run ' + sys.argv[3]])
EOF2
)
              rm -f "$tmp"
              ;;
            *) echo "unknown code $code" >&2; exit 1 ;;
          esac
          r=$(echo "$row" | cut -d, -f7)
          if [ "$rep" = 0 ]; then rate=$r; echo "   calibration: $r particle-steps/s" >&2
          else echo "$row" | tee -a "$runs"; fi
        done
      done
    done
  done
done

# Best run of each code/kind/n/threads -> dem.csv.
/usr/bin/python3 - "$runs" "$out/dem.csv" <<'EOF'
import csv, sys
best = {}
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    key = (r['code'], r['kind'], int(r['n']), int(r['threads']))
    nrun = sum(1 for q in rows if (q['code'], q['kind'], int(q['n']), int(q['threads'])) == key)
    if key not in best or float(r['particle_steps_per_s']) > float(best[key][0]['particle_steps_per_s']):
        best[key] = (r, nrun)
order = {'p2f': 0, 'liggghts': 1, 'yade': 2}
with open(sys.argv[2], 'w', newline='') as f:
    w = csv.writer(f, lineterminator='\n')
    w.writerow(['code', 'kind', 'n', 'threads', 'steps', 'seconds', 'particle_steps_per_s', 'contacts_per_sphere', 'notes'])
    for key in sorted(best, key=lambda k: (k[1] != 'mono', k[2], order.get(k[0], 9), k[3])):
        r, nrun = best[key]
        w.writerow([r['code'], r['kind'], r['n'], r['threads'], r['steps'], r['seconds'], r['particle_steps_per_s'],
                    r['contacts_per_sphere_start'],
                    'best of %d runs; contacts per sphere %s -> %s during the timed run; dt %s; %s'
                    % (nrun, r['contacts_per_sphere_start'], r['contacts_per_sphere_end'], r['dt'], r['notes'])])
print('wrote', sys.argv[2], file=sys.stderr)
EOF
