#!/usr/bin/env bash
# DEM throughput of LIGGGHTS (Debian's liggghts 3.8.0, MPI) on a pore2field `x y z r` packing,
# for side-by-side comparison with pore2field's DEM benchmark and benchmarks/reference/yade_dem.py.
#   benchmarks/reference/liggghts_dem.sh packing.txt [steps] [procs] [warmup]
# steps defaults to 1000, procs (MPI ranks, `mpirun -np`) to 1, warmup (steps run before the
# timed run, so that the neighbour lists and contact histories exist) to 50.
# Environment: E (contact Young's modulus [Pa], default 1e7, pore2field's default), DT (time
#   step [s], default 1e-7; benchmarks/dem/run.sh passes pore2field's automatic step),
#   VERLET (neighbour margin as a fraction of the smallest radius, default 0.2 as pore2field's
#   dem.verlet_margin: the skin is 2 VERLET r_min), E_RESTITUTION (default 0.99),
#   LIGGGHTS (default liggghts), MPIRUN (default mpirun), NBIN (neighbour style:
#   bin (default) or multi; multi finds no contact at all in 3.8.0, the script warns),
#   KEEP=dir to keep the data file and the log there.
# Needs: apt-get install liggghts (not a dependency of pore2field).
#
# Model (same packing, box and linear law as yade_dem.py; pore2field's law
# K_n = 2 E R_i R_j / (R_i + R_j), K_t = alpha K_n):
#   pair_style gran model hooke/stiffness tangential history (constant k_n, k_t per type pair:
#   LIGGGHTS's plain `model hooke` derives k_n from Young's modulus and a characteristic
#   velocity, which is not a linear law comparable to ours);
#   E = $E (default 1e7 Pa), alpha = k_t/k_n = 0.5, density 2500 kg/m^3, sphere-sphere friction
#   mu = tan(30 deg) = 0.57735, frictionless walls (pore2field's default walls.friction_angle 0);
#   spheres are typed by size class (1 = small, 2 = large when r_max/r_min > 1.5, split at
#   sqrt(r_min r_max)); k_n(i,j) = 2 E Ri Rj / (Ri + Rj) with the class mean radii,
#   k_n(i,wall) = 2 E Ri (pore2field's wall law, the limit R_j -> infinity);
#   gamma_n = gamma_t chosen for a normal restitution coefficient e = 0.99 of the linear
#   spring-dashpot with the class-pair effective mass (LIGGGHTS multiplies gamma by m_eff);
#   six fixed walls (fix wall/gran, same law) at the faces of the packing's box; no gravity;
#   neighbour skin 2 VERLET r_min (pairs are listed when the gap < 0.4 r_min, lists rebuilt when a
#   sphere has moved 0.2 r_min: pore2field's Verlet criterion, and Yade's verletDist = 0.2 r_min),
#   checked every step; dt = $DT (printed beside the critical step 2 sqrt(m_min / k_n,max)).
# Prints the contact statistics (sphere-sphere contacts per sphere from compute contact/atom,
# at the start and the end of each run), then one line:
#   liggghts_dem <n> <steps> <procs> <loop_seconds> <particle_steps_per_second>
# where loop_seconds is LIGGGHTS's own "Loop time" of the timed run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
packing=${1:?usage: liggghts_dem.sh packing.txt [steps] [procs] [warmup]}
steps=${2:-1000}
procs=${3:-1}
warmup=${4:-50}
liggghts=${LIGGGHTS:-liggghts}
mpirun=${MPIRUN:-mpirun}
nbin=${NBIN:-bin}
command -v "$liggghts" >/dev/null || { echo "liggghts_dem: $liggghts not found (apt-get install liggghts)" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/liggghts_dem.XXXXXX")
trap 'rm -rf "$work"' EXIT
data=$work/packing.data

# Packing -> LIGGGHTS data file (atom_style granular: id type diameter density x y z), and the
# coefficients of the law, as `-var name value` words.
young=${E:-1e7}
dt=${DT:-1e-7}
verlet=${VERLET:-0.2}
vars=$(LC_ALL=C awk -v data="$data" -v E="$young" -v alpha=0.5 -v rho=2500 -v e="${E_RESTITUTION:-0.99}" -v verlet="$verlet" '
  function cls(r) { return (two && r >= rcut) ? 2 : 1 }
  FNR == 1 { pass++ }
  pass == 1 {
    if ($1 ~ /^#/) {   # comment; "# box xmin ymin zmin xmax ymax zmax" gives the box
      s = $0; sub(/^[ \t]*#/, "", s); sub(/#.*/, "", s)
      if (split(s, w) == 7 && w[1] == "box") { for (k = 0; k < 6; k++) b[k] = w[k + 2]; hasbox = 1 }
      next
    }
    if (NF < 4) next
    n++; r = $4; sum += r
    if (n == 1 || r < rmin) rmin = r
    if (n == 1 || r > rmax) rmax = r
    { for (d = 0; d < 3; d++) { lo = $(d + 1) - r; hi = $(d + 1) + r
                      if (n == 1 || lo < bb[d]) bb[d] = lo; if (n == 1 || hi > bb[d + 3]) bb[d + 3] = hi } }
    next
  }
  pass == 2 && FNR == 1 {
    if (n == 0) { print "no sphere in packing" > "/dev/stderr"; exit 1 }
    if (!hasbox) for (k = 0; k < 6; k++) b[k] = bb[k]
    two = rmax / rmin > 1.5; rcut = sqrt(rmin * rmax)
    printf "LIGGGHTS data file from a pore2field packing\n\n%d atoms\n3 atom types\n\n", n > data
    printf "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n", b[0], b[3], b[1], b[4], b[2], b[5] > data
  }
  pass == 2 {
    if ($1 ~ /^#/ || NF < 4) next
    i++; r = $4; t = cls(r); cnt[t]++; rs[t] += r
    if (!(t in mn) || r < mn[t]) mn[t] = r
    printf "%d %d %.17g %g %.17g %.17g %.17g\n", i, t, 2 * r, rho, $1, $2, $3 > data
  }
  END {
    if (n == 0) exit 1
    pi = atan2(0, -1)
    for (t = 1; t <= 2; t++) R[t] = cnt[t] ? rs[t] / cnt[t] : rs[1] / cnt[1]
    for (t = 1; t <= 2; t++) M[t] = rho * 4 / 3 * pi * R[t] ^ 3
    le = log(e); zeta = -le / sqrt(pi * pi + le * le)
    kmax = 0
    for (a = 1; a <= 3; a++) for (c = a; c <= 3; c++) {
      if (a == 3 && c == 3) { kn = 2 * E * R[1]; meff = M[1] }           # wall-wall: unused
      else if (c == 3) { kn = 2 * E * R[a]; meff = M[a] }                 # sphere-wall
      else { kn = 2 * E * R[a] * R[c] / (R[a] + R[c]); meff = M[a] * M[c] / (M[a] + M[c]) }
      if (kn > kmax) kmax = kn
      printf " -var kn%d%d %.6g -var kt%d%d %.6g -var gn%d%d %.6g", a, c, kn, a, c, alpha * kn, a, c, 2 * zeta * sqrt(kn / meff)
      desc = desc sprintf(" kn%d%d=%.4g", a, c, kn)
      gdesc = gdesc sprintf(" gn%d%d=%.4g", a, c, 2 * zeta * sqrt(kn / meff))
    }
    mmin = rho * 4 / 3 * pi * rmin ^ 3
    printf " -var xlo %.17g -var xhi %.17g -var ylo %.17g -var yhi %.17g -var zlo %.17g -var zhi %.17g", b[0], b[3], b[1], b[4], b[2], b[5]
    printf " -var skin %.6g -var mu 0.57735026919 -var muw 0 -var young %s\n", 2 * verlet * rmin, E
    printf "liggghts_dem_setup n %d r_mean %.6g r_min %.6g r_max %.6g classes %d (n1 %d R1 %.6g n2 %d R2 %.6g) skin %.4g dt_crit(2sqrt(m_min/k_max)) %.3g%s kt=0.5kn e=%.2g zeta=%.4g%s\n", \
      n, sum / n, rmin, rmax, two + 1, cnt[1], R[1], cnt[2], (cnt[2] ? R[2] : 0), 2 * verlet * rmin, 2 * sqrt(mmin / kmax), desc, e, zeta, gdesc > "/dev/stderr"
  }' "$packing" "$packing" 2>"$work/setup") || { cat "$work/setup" >&2; exit 1; }
cat "$work/setup"
n=$(awk '/^[0-9]+ atoms$/ { print $1; exit }' "$data")

launch=("$liggghts")
if [ "$procs" -gt 1 ] || [ -n "${MPIRUN:-}" ]; then
  launch=("$mpirun" -np "$procs")
  [ "$(id -u)" = 0 ] && launch+=(--allow-run-as-root)
  [ "$procs" -gt "$(nproc)" ] && launch+=(--oversubscribe)
  launch+=("$liggghts")
fi
# shellcheck disable=SC2086  # $vars is a list of -var words
(cd "$work" && "${launch[@]}" -echo none -log "$work/log.liggghts" -in "$here/liggghts_dem.in" \
   -var data "$data" -var steps "$steps" -var warmup "$warmup" -var dt "$dt" -var nbin "$nbin" \
   $vars > "$work/screen" 2>&1) || { tail -30 "$work/screen" >&2; exit 1; }
if [ -n "${KEEP:-}" ]; then mkdir -p "$KEEP"; cp "$work/log.liggghts" "$work/screen" "$data" "$KEEP/"; fi
# thermo lines: step atoms zavg zmax ke (first and last of each run)
awk '$1 ~ /^[0-9]+$/ && NF == 5 { printf "liggghts_dem_contacts step %s atoms %s Z(sphere-sphere) %s Zmax %s ke %s\n", $1, $2, $3, $4, $5 }' "$work/log.liggghts"
grep -E "^(Neighbor list builds|Dangerous builds|WARNING)" "$work/log.liggghts" | tail -4 | sed 's/^/liggghts_dem_log /'
# (LIGGGHTS 3.8.0's `neighbor ... multi` gives granular pair styles an empty list: no contact.)
z0=$(awk '$1 ~ /^[0-9]+$/ && NF == 5 { print $3; exit }' "$work/log.liggghts")
awk -v z="$z0" 'BEGIN { exit !(z + 0 > 0) }' || echo "liggghts_dem: WARNING no sphere-sphere contact seen (Z = $z0): not a contact workload" >&2
loop=$(awk '/^Loop time of/ { t = $4 } END { print t }' "$work/log.liggghts")
[ -n "$loop" ] || { tail -30 "$work/screen" >&2; exit 1; }
awk -v n="$n" -v s="$steps" -v p="$procs" -v t="$loop" \
  'BEGIN { printf "liggghts_dem %d %d %d %.3f %.6g\n", n, s, p, t, n * s / t }'
