#!/usr/bin/env bash
# Coupled accuracy beyond one sample: the Terzaghi case of config/oedometer.yaml on several
# packings (cloud seeds) and on a column 3 times taller (3 times the spheres, 9 times the
# duration: the same range of T = c_v t / H^2). One CSV row per run with the settlement and
# pore-pressure errors the run reports against Terzaghi's solution from the sample's own K and
# modulus.
#   benchmarks/coupled/terzaghi_samples.sh [seeds...]     (default seeds 21-25, then the tall column)
# Environment: P2F (binary), OUT (default benchmarks/results), TALL=0 skips the tall column.
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${P2F:-$root/build/apps/pore2field/pore2field}
out=${OUT:-$root/benchmarks/results}
csv=$out/terzaghi_samples.csv
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seeds=${*:-21 22 23 24 25}
[ -s "$csv" ] || echo "case,seed,n,height_ratio,coupled_s,steps,settlement_error,pressure_error,K,M" > "$csv"
run_case() {  # <name> <seed> <n> <aspect_z> <duration_ms>
  local name=$1 seed=$2 n=$3 az=$4 dur=$5 yaml=$work/$1.yaml log=$work/$1.log
  sed -e "s/^  seed:.*/  seed: $seed/" -e "s/^  n:.*/  n: $n/" -e "s/^  aspect:.*/  aspect: [1, 1, $az]/" \
      -e "s/^    duration:.*/    duration: $dur ms/" -e "s|^\(  directory:\).*|\1 $work/out_$name|" \
      "$root/config/oedometer.yaml" > "$yaml"
  echo "== $name" >&2
  "$bin" -q run "$yaml" > "$log" 2>&1 || { echo "$name failed:" >&2; tail -5 "$log" >&2; return; }
  /usr/bin/python3 - "$log" "$name" "$seed" "$n" "$az" >> "$csv" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
run = re.search(r'coupled run\s+(\d+) coupled steps in ([\d.]+) s', text)
err = re.search(r'settlement ([\d.]+) %, pore pressure ([\d.]+) %', text)
k = re.search(r'permeability \(z\)\s+K = ([\d.e+-]+) m\^2', text)
m = re.search(r'oedometric modulus\s+M = ([\d.e+-]+) Pa', text)
if not (run and err and k and m):
    sys.exit('cannot parse the report of ' + sys.argv[1] + ':\n' + text)
print(','.join([sys.argv[2], sys.argv[3], sys.argv[4], str(float(sys.argv[5]) / 2.5), run.group(2), run.group(1),
                str(float(err.group(1)) / 100), str(float(err.group(2)) / 100), k.group(1), m.group(1)]))
PY
  tail -1 "$csv" >&2
}
for s in $seeds; do run_case "seed_$s" "$s" 1000 2.5 50; done
[ "${TALL:-1}" = 0 ] || run_case "tall_seed_21" 21 3000 7.5 450
