#!/usr/bin/env bash
# Three-point bending sweep (Ji et al. 2015, Section 3, Figs 4-5): flexural strength against brine
# volume for particle diameters 10, 15, 20 mm and regular and irregular packing.
#   tools/bending_sweep.sh [--quick] [-o DIR]     (default DIR: runs/bending_sweep)
# --quick: D = 20 and 10 mm, regular packing, three brine volumes (a few minutes).
# Writes DIR/bending_sweep.csv, DIR/bending_sweep.png and DIR/fits.json; one run folder per point.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=$repo/runs/bending_sweep
quick=0
while [ $# -gt 0 ]; do
  case $1 in
  --quick) quick=1 ;;
  -o) out=$2; shift ;;
  *) echo "bending_sweep.sh: unknown option '$1' (allowed: --quick, -o DIR)" >&2; exit 2 ;;
  esac
  shift
done
"$repo/tools/build.sh" >&2
export OMP_PROC_BIND=${OMP_PROC_BIND:-spread} OMP_PLACES=${OMP_PLACES:-threads}

# (salinity ppt, temperature C) pairs: brine volume 0.0009 ... 0.147 (Eq. 6), inside Table I's
# ranges S 0.1-7 ppt, T -20 to -1 C.
brine_all="0.3:-20 1.0:-20 2.0:-15 3.0:-10 5.0:-8 6.0:-5 7.0:-4 7.0:-2.4"
if [ $quick -eq 1 ]; then
  diameters="0.020 0.010"
  packings="cubic"
  brine="1.0:-20 5.0:-8 7.0:-4"
else
  diameters="0.020 0.015 0.010"
  packings="cubic random"
  brine=$brine_all
fi
mkdir -p "$out"
start=$(date +%s)
for D in $diameters; do
  for P in $packings; do
    for st in $brine; do
      S=${st%%:*}
      T=${st##*:}
      dir="$out/D${D}_${P}_S${S}_T${T}"
      echo "[sweep] D = $D m, $P packing, S = $S ppt, T = $T C" >&2
      "$repo/build/icedem" run "$repo/cases/bending/beam.toml" -o "$dir" -q \
        --set ice.diameter="$D" --set beam.packing="$P" --set bond.salinity="$S" --set bond.temperature="$T"
    done
  done
done
end=$(date +%s)
echo "[sweep] $(( end - start )) s for the runs" >&2
/usr/bin/python3 "$repo/tools/plot_bending.py" "$out" --wall-time "$(( end - start ))"
