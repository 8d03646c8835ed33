#!/usr/bin/env bash
# Runs case files as one batch on a GPU node from the bundle for at most LIMIT seconds of wall
# time, into /tmp/NAME; given again on the same node it goes on from the batch's checkpoint there.
# Each case is packed into OUT without checkpoint: OUT/CASE.tar.gz (summary, records as loads.h5,
# resolved case) and OUT/CASE_snap.tar.gz (its snapshots), so that no file passes 16 MiB for
# batches of up to about 70 000 particles; the batch's own files go into OUT/NAME_root.tar.gz.
#   tools/device_batch.sh BUNDLE OUT NAME LIMIT CASE.toml [CASE.toml ...]
# (the cases are paths inside the bundle, e.g. cases/bohai/jacket4_2D_0deg.toml)
set -uo pipefail
if [ $# -lt 5 ]; then
  sed -n '2,8p' "$0" >&2
  exit 2
fi
bundle=$(realpath "$1") out=$(realpath "$2") name=$3 limit=$4
shift 4
export OMP_PROC_BIND=false HDF5_USE_FILE_LOCKING=FALSE
run=/tmp/$name
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
cd "$bundle" || exit 2
if [ -f "$run/checkpoint.h5" ]; then
  echo "continuing $run from its checkpoint"
  ./icedem.sh run --restart "$run" -q --wall-limit "$limit" >"$run.log" 2>&1
else
  ./icedem.sh run "$@" -o "$run" -q --wall-limit "$limit" >"$run.log" 2>&1
fi
echo "batch rc=$? after $SECONDS s"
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
ls -la "$out"
