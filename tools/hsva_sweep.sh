#!/usr/bin/env bash
# Runs the four HSVA velocity cases (cases/hsva/cone_v040 ... v380), all at once (each run is
# small, so on a GPU several share the card well), then prints their load statistics.
#   tools/hsva_sweep.sh [-o DIR] [--icedem PATH] [extra icedem run options, e.g. --set run.end_time=2]
# Default DIR: runs/hsva. From a GPU bundle: gpu-bundle/hsva_sweep.sh (uses the bundle's icedem).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ -x "$here/icedem.sh" ]; then # inside a GPU bundle
  icedem=$here/icedem.sh
  cases=$here/cases/hsva
  out=$here/runs/hsva
else
  repo=$(cd "$here/.." && pwd)
  "$repo/tools/build.sh" >&2
  icedem=$repo/build/icedem
  cases=$repo/cases/hsva
  out=$repo/runs/hsva
fi
extra=()
while [ $# -gt 0 ]; do
  case $1 in
  -o) out=$2; shift ;;
  --icedem) icedem=$2; shift ;;
  *) extra+=("$1") ;;
  esac
  shift
done
mkdir -p "$out"
pids=()
for v in 040 100 200 380; do
  "$icedem" run "$cases/cone_v$v.toml" -o "$out/cone_v$v" -q "${extra[@]}" >"$out/cone_v$v.log" 2>&1 &
  pids+=($!)
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
for v in 040 100 200 380; do
  echo "== cone_v$v"
  grep -E '"(status|particles|steps|wall_time_s|particle_steps_per_s|simulated_time_s|F0_N|Fb_N|Fc_N|mean_N|std_N|frequency_Hz|frequency_peaks_Hz|breaking_peaks|F0_N_z|mean_N_z|bonds_intact)"' \
    "$out/cone_v$v/summary.json" || tail -3 "$out/cone_v$v.log"
done
exit $status
