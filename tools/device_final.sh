#!/usr/bin/env bash
# The HSVA reference cases at all four speeds as one batch (7 s each), then both Bohai cones for
# what is left of BUDGET seconds, on one GPU node from the bundle; records, summaries and
# snapshots of each case packed into OUT, two cases a pack (OUT/hsva_slow.tar.gz: 0.04 and 0.1 m/s, OUT/hsva_fast.tar.gz: 0.2 and 0.38 m/s). Each Bohai cone is packed with its checkpoint in two
# parts (OUT/bohai_CONE.tar.gz without its snapshots, OUT/bohai_CONE_snap.tar.gz with them), so
# no file passes 16 MiB. `device_final.sh OUT BUDGET --continue DIR` runs the Bohai batch on from
# its checkpoint for BUDGET seconds, skipping HSVA: from /tmp/bohai where an earlier call left it on
# the same node, else from the packs in DIR.
# HSVA_WALL_LIMIT 0 skips HSVA. Extra settings for every case: ICEDEM_SET="key=value ...".
#   device_final.sh OUT [BUDGET] [HSVA_WALL_LIMIT | --continue DIR]
set -uo pipefail
out=$1
BUDGET=${2:-560}
HSVA_LIMIT=${3:-400}
packs=
if [ "${3:-}" = --continue ]; then
  packs=$(realpath "$4")
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cd "$here"
export OMP_PROC_BIND=false
sets=()
for kv in ${ICEDEM_SET:-}; do sets+=(--set "$kv"); done
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader

pack_bohai() { # at most 16 MiB a file: the batch's own files, then each cone and its snapshots
  [ -d /tmp/bohai ] || return
  (cd /tmp && find bohai -maxdepth 1 -type f -print0 | tar -czf "$out/bohai_root.tar.gz" --null -T -)
  for c in upward downward; do
    [ -d /tmp/bohai/$c ] || continue
    tar -C /tmp -czf "$out/bohai_$c.tar.gz" --exclude=snapshots.h5 --exclude=snapshots.xdmf "bohai/$c"
    tar -C /tmp -czf "$out/bohai_${c}_snap.tar.gz" "bohai/$c/snapshots.h5" "bohai/$c/snapshots.xdmf"
  done
}

if [ -n "$packs" ]; then
  if [ -f /tmp/bohai/checkpoint.h5 ]; then # a batch keeps one checkpoint for all its cases
    echo "continuing from /tmp/bohai on this node"
  else
    for t in "$packs"/bohai_*.tar.gz; do tar -C /tmp -xzf "$t"; done
  fi
  ./icedem.sh run --restart /tmp/bohai -q --wall-limit "$((BUDGET - SECONDS))" >"$out/bohai.log" 2>&1
  echo "bohai rc=$? after ${SECONDS} s"
  pack_bohai
  grep -h -E '"(case|status|simulated_time_s|F0_N|Fb_N|F0_N_z|Fx_step_max_N|bonds_intact)"' /tmp/bohai/*/summary.json
  ls -la "$out"
  exit 0
fi
if [ "$HSVA_LIMIT" != 0 ]; then
  ./icedem.sh run cases/hsva/cone_v040.toml cases/hsva/cone_v100.toml cases/hsva/cone_v200.toml cases/hsva/cone_v380.toml \
    --set run.end_time=7 --set run.snapshot_interval=1.0 "${sets[@]}" -o /tmp/hsva -q --wall-limit "$HSVA_LIMIT" >/tmp/hsva.log 2>&1
  echo "hsva rc=$? after ${SECONDS} s"
  mv /tmp/hsva.log /tmp/hsva/
  # Two cases a pack: a file may be at most 16 MiB (the four together passed it), and a call
  # returns at most 8 files (these 2, the Bohai batch's 5 and its log).
  tar -C /tmp -czf "$out/hsva_slow.tar.gz" --exclude=checkpoint.h5 hsva/hsva.log hsva/cone_v040 hsva/cone_v100
  tar -C /tmp -czf "$out/hsva_fast.tar.gz" --exclude=checkpoint.h5 hsva/cone_v200 hsva/cone_v380
fi
# Both Bohai cones as one batch, for what the remaining time allows (a checkpoint at the stop).
left=$((BUDGET - SECONDS))
[ "$left" -gt 60 ] && ./icedem.sh run cases/bohai/upward.toml cases/bohai/downward.toml --set run.snapshot_interval=2.0 "${sets[@]}" -o /tmp/bohai -q \
  --wall-limit "$left" >"$out/bohai.log" 2>&1
echo "bohai rc=$? after ${SECONDS} s"
pack_bohai
cat /tmp/hsva/*/summary.json /tmp/bohai/*/summary.json 2>/dev/null | grep -E '"(case|status|simulated_time_s|F0_N|Fb_N|Fc_N|F0_N_z|frequency_Hz|Fx_step_max_N|bonds_intact|bonds_initial|wall_time_s|particle_steps_per_s)"'
ls -la "$out"
