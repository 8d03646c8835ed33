#!/usr/bin/env bash
# An ensemble of one case: K copies whose structure sits 1 um apart across the flow (y), run side
# by side as one batch, then the spread of their load statistics. Ice-breaking traces diverge
# chaotically, so the spread over the members is the tolerance any comparison of two runs (CPU
# against GPU, one code version against another) can claim.
#   tools/ensemble.sh CASE.toml [-k K] [--offset METRES] [-o DIR] [--icedem PATH] [icedem run options]
# Default K = 3, offset 1e-6 m, DIR = runs/ensemble_<case>. Without --icedem it uses the bundle's
# icedem inside a GPU bundle, else it builds build/. A batch stopped by --wall-limit prints the
# spread so far and exits 4; it continues with `icedem run --restart DIR/runs`. Options after
# the case go to icedem run; a --set structure.position there would undo the offsets.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
[ $# -ge 1 ] || { sed -n 2,10p "${BASH_SOURCE[0]}"; exit 2; }
case_file=$1
shift
k=3
offset=1e-6
out=
icedem=
extra=()
while [ $# -gt 0 ]; do
  case $1 in
  -k) k=$2; shift ;;
  --offset) offset=$2; shift ;;
  -o) out=$2; shift ;;
  --icedem) icedem=$2; shift ;;
  *) extra+=("$1") ;;
  esac
  shift
done
if [ -z "$icedem" ]; then # no --icedem: the bundle's, or the project's build
  if [ -x "$here/icedem.sh" ]; then
    icedem=$here/icedem.sh
  else
    "$here/build.sh" >&2
    icedem=$here/../build/icedem
  fi
fi
[ -f "$case_file" ] || { echo "ensemble.sh: $case_file: no such case file" >&2; exit 2; }
stem=$(basename "$case_file" .toml)
out=${out:-runs/ensemble_$stem}
mkdir -p "$out/members"
members=()
for ((m = 0; m < k; m++)); do
  member=$out/members/${stem}_m$m.toml
  # the structure's position line, y moved by (m - (k-1)/2) * offset
  python3 - "$case_file" "$member" "$m" "$k" "$offset" <<'PY'
import re, sys
src, dst, m, k, off = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5])
text = open(src).read()
section = text.index("[structure]")
pat = re.compile(r"^position\s*=\s*\[([^,\]]+),([^,\]]+),([^\]]+)\]", re.M)
hit = pat.search(text, section)
if not hit:
    sys.exit(f"ensemble.sh: {src}: no position = [x, y, z] under [structure]")
y = float(hit.group(2)) + (m - (k - 1) / 2) * off
line = f"position = [{hit.group(1).strip()}, {y:.12g}, {hit.group(3).strip()}]"
text = text[:hit.start()] + line + text[hit.end():]
open(dst, "w").write(text)
PY
  members+=("$member")
done
# a run stopped by --wall-limit (status 4) has written its members' summaries up to where it
# stopped: print their spread all the same, then exit with the run's status
rc=0
"$icedem" run "${members[@]}" -o "$out/runs" "${extra[@]}" || rc=$?
python3 - "$out/runs" <<'PY'
import json, pathlib, sys
rows = [json.loads(p.read_text()) for p in sorted(pathlib.Path(sys.argv[1]).glob("*/summary.json"))]
if not rows:
    sys.exit(0)  # the run wrote no summary (bad input, say): its own message and status stand
keys = ["F0_N", "Fb_N", "Fc_N", "mean_N", "std_N", "frequency_Hz", "F0_N_z", "bonds_intact"]
times = [r["simulated_time_s"] for r in rows if "simulated_time_s" in r]
reached = f", simulated {min(times):.4g}-{max(times):.4g} s" if times else ""
print(f"{len(rows)} members ({rows[0].get('backend', '?')}{reached})")
for key in keys:
    vals = [r[key] for r in rows if key in r]
    if vals:
        mid = sorted(vals)[len(vals) // 2]
        spread = (max(vals) - min(vals)) / 2 / abs(mid) if mid else float("nan")
        print(f"{key:14s} min {min(vals):10.4g}  max {max(vals):10.4g}  half-spread {100 * spread:5.1f}% of the median")
PY
exit $rc
