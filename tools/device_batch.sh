#!/usr/bin/env bash
# Runs case files as one batch on a GPU node from the bundle for at most LIMIT seconds of wall
# time, into /tmp/NAME; given again on the same node it goes on from the batch's checkpoint there.
# Each case is packed into OUT: OUT/CASE.tar.gz (summary, records as loads.h5, resolved case) and
# OUT/CASE_snap.tar.gz (its snapshots); the batch's own files go into OUT/NAME_root.tar.gz. A run
# stopped by the limit also leaves its checkpoint, xz-compressed, as OUT/NAME_checkpoint.h5.xz.
# Every file over 15 MiB (ICEDEM_BATCH_PIECE, a size such as 15M or 20K) is cut into pieces FILE.aa,
# FILE.ab, ... (cat them to join), so that none passes the 16 MiB a call brings back.
#   tools/device_batch.sh [--from DIR] BUNDLE OUT NAME LIMIT CASE.toml [CASE.toml ...]
# (the cases are paths inside the bundle, e.g. cases/bohai/jacket4_2D_0deg.toml)
# --from DIR: where /tmp/NAME holds no checkpoint, a fresh node continues the run from what an
# earlier call brought back: DIR holds those packs and the checkpoint (whole or in pieces), which
# are unpacked into /tmp first. Without a checkpoint in DIR the run starts from the case files.
set -uo pipefail
from=
if [ "${1:-}" = --from ]; then
  from=$(realpath "$2")
  shift 2
fi
if [ $# -lt 5 ]; then
  sed -n '2,13p' "$0" >&2
  exit 2
fi
bundle=$(realpath "$1") out=$(realpath "$2") name=$3 limit=$4
shift 4
export OMP_PROC_BIND=false HDF5_USE_FILE_LOCKING=FALSE
run=/tmp/$name
piece=${ICEDEM_BATCH_PIECE:-15M}
pieceBytes=$(numfmt --from=iec "$piece") || exit 2
joined() { # joined FILE: the file, or its pieces FILE.aa FILE.ab ... in order, to stdout
  if [ -f "$1" ]; then cat "$1"; else cat "$1".??; fi
}
present() { [ -f "$1" ] || [ -f "$1.aa" ]; }
! command -v nvidia-smi >/dev/null || nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
if [ -n "$from" ] && [ ! -f "$run/checkpoint.h5" ] && present "$from/${name}_checkpoint.h5.xz"; then
  echo "unpacking $name from $from"
  rm -rf "$run"
  for pack in "$from"/*.tar.gz "$from"/*.tar.gz.aa; do
    [ -e "$pack" ] || continue
    joined "${pack%.aa}" | tar -C /tmp -xz || { echo "device_batch.sh: cannot unpack $pack" >&2; exit 1; }
  done
  mkdir -p "$run"
  joined "$from/${name}_checkpoint.h5.xz" | xz -d >"$run/checkpoint.h5" ||
    { echo "device_batch.sh: cannot unpack the checkpoint from $from" >&2; exit 1; }
fi
cd "$bundle" || exit 2
if [ -f "$run/checkpoint.h5" ]; then
  echo "continuing $run from its checkpoint"
  ./icedem.sh run --restart "$run" -q --wall-limit "$limit" >"$run.log" 2>&1
else
  ./icedem.sh run "$@" -o "$run" -q --wall-limit "$limit" >"$run.log" 2>&1
fi
status=$?
echo "batch rc=$status after $SECONDS s"
tail -n 3 "$run.log"
# A batch keeps a folder per case; a single case writes into the run's folder itself.
cases=()
for d in "$run"/*/; do [ -f "$d/summary.json" ] && cases+=("$name/$(basename "$d")"); done
[ ${#cases[@]} = 0 ] && [ -f "$run/summary.json" ] && cases=("$name")
for rel in "${cases[@]}"; do
  c=$(basename "$rel")
  grep -h -E '"(status|simulated_time_s|particle_steps_per_s)"' "/tmp/$rel/summary.json" | tr -d '\n'
  echo "  ($c)"
  tar -C /tmp -czf "$out/$c.tar.gz" --exclude=checkpoint.h5 --exclude='snapshots*' --exclude=loads.csv \
    --exclude='*.tmp*' --exclude='*.log' "$rel"
  snaps=$(cd /tmp && ls "$rel"/snapshots.* 2>/dev/null)
  [ -n "$snaps" ] && tar -C /tmp -czf "$out/${c}_snap.tar.gz" $snaps
done
[ "${cases[0]:-}" = "$name" ] || (cd /tmp && find "$name" -maxdepth 1 -type f ! -name checkpoint.h5 -print0 |
  tar -czf "$out/${name}_root.tar.gz" --null -T -)
# Exit status 4: stopped by the wall limit with a checkpoint to go on from.
[ $status = 4 ] && [ -f "$run/checkpoint.h5" ] && xz -T0 -3 -c "$run/checkpoint.h5" >"$out/${name}_checkpoint.h5.xz"
for f in "$out"/*; do
  [ -f "$f" ] && [ "$(stat -c %s "$f")" -gt "$pieceBytes" ] || continue
  split -b "$piece" "$f" "$f." && rm "$f"
done
ls -la "$out"
exit $status
