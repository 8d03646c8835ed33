#!/usr/bin/env bash
# icedem against LAMMPS' bonded-particle model on the CPUs of this machine, per core, in one run:
# LAMMPS is built from Debian's source package (the suite ICEDEM_LAMMPS_SUITE, default trixie, whose
# LAMMPS has the BPM package) with the BPM and GRANULAR packages, serial, Release, and cached under
# .cache/lammps; then, one thread each:
#   (1) "sheet": the same sheet in both codes, a single layer of equal spheres on a triangular
#       lattice, each bonded to its 6 neighbours (bond_style bpm/rotational, fix nve/bpm/sphere)
#       with granular contacts between unbonded spheres (pair_style gran/hooke/history), struck at
#       its centre by a bonded ball; icedem's `bench` sheet of the same count (the HSVA ice on the
#       hexagonal lattice, Hertz-Mindlin contacts, the water and the cone breaking it);
#   (2) "impact": LAMMPS' own bonded-plate impact example (examples/bpm/impact/in.bpm.impact.rotational
#       of the source, as shipped) against icedem's bench at the example's atom count.
# Each row of OUT/lammps_compare.csv gives the code, case, particles, bonds, steps, seconds and
# particle-steps/s and bond-steps/s; the table printed at the end gives icedem's rate over LAMMPS'.
#   tools/lammps_compare.sh [-o OUT] [--sizes 1e4,1e5] [--steps N] [--no-impact]
# (OUT default runs/lammps; N default 1000 timed steps after 200 of warm-up, in both codes).
# ICEDEM_LAMMPS_CACHE moves the cache (default .cache/lammps); ICEDEM_LAMMPS_KEEP=DIR keeps the
# runs' inputs and logs in DIR (LAMMPS' timing breakdown by section is in each log).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=$repo/runs/lammps sizes=1e4,1e5 steps=1000 impact=1
while [ $# -gt 0 ]; do
  case $1 in
  -o) out=$2; shift 2 ;;
  --sizes) sizes=$2; shift 2 ;;
  --steps) steps=$2; shift 2 ;;
  --no-impact) impact=0; shift ;;
  *) sed -n '2,18p' "$0" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
out=$(cd "$out" && pwd)
cache=${ICEDEM_LAMMPS_CACHE:-$repo/.cache/lammps} suite=${ICEDEM_LAMMPS_SUITE:-trixie}
lmp=$cache/bin/lmp

# --- LAMMPS from Debian's source package, built once -------------------------------------------
if [ ! -x "$lmp" ]; then
  mkdir -p "$cache/src"
  "$repo/tools/debian_source.sh" lammps "$cache/src" "$suite" >&2
  orig=$(ls "$cache"/src/lammps_*.orig.tar.* 2>/dev/null | head -1)
  deb=$(ls "$cache"/src/lammps_*.debian.tar.* 2>/dev/null | head -1)
  [ -n "$orig" ] && [ -n "$deb" ] || { echo "lammps_compare.sh: no LAMMPS source package from $suite" >&2; exit 1; }
  src=$(find "$cache/src" -mindepth 1 -maxdepth 1 -type d -name 'lammps*' | head -1)
  if [ -z "$src" ]; then
    tar -C "$cache/src" -xf "$orig"
    src=$(find "$cache/src" -mindepth 1 -maxdepth 1 -type d -name 'lammps*' | head -1)
    tar -C "$src" -xf "$deb"
    for p in $(grep -v '^#' "$src/debian/patches/series"); do patch -d "$src" -p1 --forward <"$src/debian/patches/$p" >&2; done
  fi
  mkdir -p "$cache/build" "$cache/bin"
  cmake -S "$src/cmake" -B "$cache/build" -DCMAKE_BUILD_TYPE=Release -DBUILD_MPI=OFF -DBUILD_OMP=OFF \
    -DPKG_BPM=ON -DPKG_GRANULAR=ON -DBUILD_SHARED_LIBS=OFF -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_FFMPEG=OFF \
    -DWITH_GZIP=OFF >&2
  cmake --build "$cache/build" -j "$(nproc)" >&2
  cp "$cache/build/lmp" "$lmp"
  basename "$orig" >"$cache/bin/VERSION"
fi
src=$(find "$cache/src" -mindepth 1 -maxdepth 1 -type d -name 'lammps*' | head -1)

# --- icedem, the default CPU build -------------------------------------------------------------
"$repo/tools/build.sh" >&2
icedem=$repo/build/icedem
export OMP_PROC_BIND=false OMP_NUM_THREADS=1
cpu=$(lscpu | awk -F: '/Model name/ {gsub(/^ +/, "", $2); print $2; exit}')
label="$cpu, 1 core, $(date -u +%F)"
csv=$out/lammps_compare.csv
[ -f "$csv" ] || echo "label,code,case,particles,bonds,steps,seconds,particle_steps_per_s,bond_steps_per_s" >"$csv"
work=${ICEDEM_LAMMPS_KEEP:-$(mktemp -d)}
mkdir -p "$work"
[ -n "${ICEDEM_LAMMPS_KEEP:-}" ] || trap 'rm -rf "$work"' EXIT

# LAMMPS' own timing of its last run: "Loop time of T on P procs for S steps with A atoms"; the
# bonds are those create_bonds made ("Added N bonds", the plate's and the ball's together).
lammps_row() { # lammps_row CASE LOG
  python3 - "$1" "$2" "$label" "$(cat "$cache/bin/VERSION")" >>"$csv" <<'EOF'
import re, sys
case, log, label, version = sys.argv[1:]
text = open(log).read()
loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", text)
if not loops:
    sys.exit(f"lammps_compare.sh: no loop time in {log}")
t, steps, atoms = loops[-1]
t, steps, atoms = float(t), int(steps), int(atoms)
added = sum(int(n) for n in re.findall(r"Added (\d+) bonds", text))
print(f'"{label}",LAMMPS {version.split("_")[1].split(".orig")[0]},{case},{atoms},{added},{steps},{t:.6g},'
      f"{atoms * steps / t:.6g},{added * steps / t:.6g}")
EOF
}
icedem_row() { # icedem_row CASE PARTICLES
  "$icedem" bench --particles "$2" --steps "$steps" --warmup 200 --threads 1 -o "$work/bench_$1" \
    --label "$label" >&2
  python3 - "$1" "$work/bench_$1/bench.csv" "$label" >>"$csv" <<'EOF'
import csv, sys
case, path, label = sys.argv[1:]
row = list(csv.DictReader(open(path)))[-1]
print(f'"{label}",icedem,{case},{int(float(row["particles"]))},{int(float(row["bonds"]))},{row["steps"]},'
      f'{row["seconds"]},{row["particle_steps_per_s"]},{row["bond_steps_per_s"]}')
EOF
}

# --- (1) the same sheet ------------------------------------------------------------------------
for n in ${sizes//,/ }; do
  count=$(python3 -c "print(int(float('$n')))")
  # The sheet's data file: spheres of diameter 1 (density 1, LAMMPS' reduced units) on a triangular
  # lattice of spacing 1 in the plane z = 0, about count of them in a rectangle 3.5 : 2.8 like the
  # bench's; a ball of radius 3 on a simple-cubic lattice of spacing 1 just above its centre.
  python3 - "$count" "$work/sheet_$n.data" <<'EOF'
import math, sys
count, path = int(sys.argv[1]), sys.argv[2]
h = math.sqrt(3.0) / 2.0
nx = max(2, round(math.sqrt(count * 3.5 / 2.8 * h)))
ny = max(2, round(count / nx))
atoms = [(1, (i + 0.5 * (j % 2), j * h, 0.0)) for j in range(ny) for i in range(nx)]
cx, cy, cz = 0.5 * nx, 0.5 * ny * h, 3.6
r = 3
atoms += [(2, (cx + a, cy + b, cz + c)) for a in range(-r, r + 1) for b in range(-r, r + 1)
          for c in range(-r, r + 1) if a * a + b * b + c * c <= r * r]
with open(path, "w") as f:
    f.write(f"bonded sheet for lammps_compare.sh\n\n{len(atoms)} atoms\n1 atom types\n2 bond types\n\n")
    f.write(f"-2 {nx + 2} xlo xhi\n-2 {ny * h + 2} ylo yhi\n-4 {cz + r + 4} zlo zhi\n\nAtoms # bpm/sphere\n\n")
    for k, (mol, (x, y, z)) in enumerate(atoms, 1):
        f.write(f"{k} {mol} 1 1.0 1.0 {x:.6f} {y:.6f} {z:.6f}\n")  # id, molecule, type, diameter, density
EOF
  cat >"$work/sheet_$n.in" <<EOF
units           lj
dimension       3
boundary        f f f
atom_style      bpm/sphere
special_bonds   lj 0.0 1.0 1.0 coul 0.0 1.0 1.0
newton          on off
comm_modify     vel yes cutoff 2.6
read_data       $work/sheet_$n.data extra/bond/per/atom 8 extra/special/per/atom 50
group           plate molecule 1
group           projectile molecule 2
neighbor        1.0 bin
pair_style      gran/hooke/history 1.0 NULL 0.5 NULL 0.1 1
pair_coeff      1 1
fix             1 all nve/bpm/sphere
create_bonds    many plate plate 1 0.0 1.05
create_bonds    many projectile projectile 2 0.0 1.05
neighbor        0.3 bin
special_bonds   lj 0.0 1.0 1.0 coul 1.0 1.0 1.0
bond_style      bpm/rotational
bond_coeff      1 1.0 0.2 0.02 0.02 0.05 0.01 0.01 0.01 0.1 0.2 0.002 0.002
bond_coeff      2 1.0 0.2 0.02 0.02 0.20 0.04 0.04 0.04 0.1 0.2 0.002 0.002
velocity        projectile set 0.0 0.0 -0.05
timestep        0.05
thermo          100
thermo_modify   lost ignore lost/bond ignore
run             200
run             $steps
EOF
  (cd "$work" && "$lmp" -in "sheet_$n.in" -log "sheet_$n.log" -screen none) || { cat "$work/sheet_$n.log" >&2; exit 1; }
  lammps_row sheet "$work/sheet_$n.log"
  icedem_row sheet "$n"
done

# --- (2) LAMMPS' own impact example, as shipped -------------------------------------------------
if [ $impact = 1 ]; then
  ex=$src/examples/bpm/impact
  (cd "$work" && "$lmp" -in "$ex/in.bpm.impact.rotational" -log impact.log -screen none) ||
    { cat "$work/impact.log" >&2; exit 1; }
  lammps_row impact "$work/impact.log"
  atoms=$(python3 -c "import csv, sys; print(list(csv.DictReader(open(sys.argv[1])))[-1]['particles'])" "$csv")
  icedem_row impact "$atoms"
fi

# --- the ratios ---------------------------------------------------------------------------------
python3 - "$csv" "$label" <<'EOF'
import csv, sys
path, label = sys.argv[1:]
rows = [r for r in csv.DictReader(open(path)) if r["label"] == label]
print(f"{label}: icedem / LAMMPS per core")
print(f"{'case':8} {'particles':>10} {'LAMMPS p-steps/s':>17} {'icedem p-steps/s':>17} {'ratio':>6} {'bond-steps ratio':>17}")
lam = [r for r in rows if r["code"].startswith("LAMMPS")]
ice = [r for r in rows if r["code"] == "icedem"]
for a, b in zip(lam, ice):
    p = float(b["particle_steps_per_s"]) / float(a["particle_steps_per_s"])
    q = float(b["bond_steps_per_s"]) / float(a["bond_steps_per_s"])
    print(f"{a['case']:8} {a['particles']:>10} {float(a['particle_steps_per_s']):17.4g} "
          f"{float(b['particle_steps_per_s']):17.4g} {p:6.2f} {q:17.2f}")
EOF
