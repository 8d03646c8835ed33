#!/usr/bin/env bash
# How a wide sheet is driven: the Bohai-scale sheet (cases/bohai/wide_sheet.toml) scaled to
# 40 m x 30 m, without a cone in reach, dragged through its side edges at SPEED (default 2 m/s:
# the water drag of still water on the sheet, 16 x 52 Pa, times its 15 m half-width puts about
# 12.5 kN/m on each driven edge, the load the 435 m wide sheet's edges carry at 0.5 m/s) for
# 0.05 s, once against still water and once with the water drifting with the ice. Prints the
# bonds each lost; tools/where_bonds_broke.py RUN tells where.
#   tools/drive_check.sh [-o DIR] [--speed V] [--icedem PATH]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
icedem=$here/../build/icedem
out=runs/drive_check
v=2.0
while [ $# -gt 0 ]; do
  case $1 in
  -o) out=$2; shift ;;
  --speed) v=$2; shift ;;
  --icedem) icedem=$2; shift ;;
  *) echo "drive_check.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$icedem" ] || "$here/build.sh" >&2
common=(--set plate.length=40 --set plate.width=30 --set "structure.position=[500.0, 15.0, 0.0]"
  --set "plate.drive_velocity=[$v, 0.0, 0.0]" --set run.end_time=0.05 --set run.snapshot_interval=0.01 -q)
"$icedem" run "$here/../cases/bohai/wide_sheet.toml" -o "$out/still_water" "${common[@]}" \
  --set "water.current=[0.0, 0.0, 0.0]"
"$icedem" run "$here/../cases/bohai/wide_sheet.toml" -o "$out/water_with_ice" "${common[@]}" \
  --set "water.current=[$v, 0.0, 0.0]"
for r in still_water water_with_ice; do
  python3 - "$out/$r/summary.json" "$r" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]}: {s['particles']} particles, {s['bonds_initial'] - s['bonds_intact']} of {s['bonds_initial']} bonds broken in {s['simulated_time_s']:.3f} s")
PY
done
