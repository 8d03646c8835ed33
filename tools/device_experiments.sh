#!/usr/bin/env bash
# Runs experiments of tools/experiments.sh in turn on one GPU node from the bundle and packs
# each one's records, summaries and snapshots (no checkpoints) into OUT/NAME.tar.gz.
#   tools/device_experiments.sh BUNDLE OUT END WALL_LIMIT NAME [NAME ...]
set -uo pipefail
bundle=$1 out=$2 end=$3 limit=$4
shift 4
export OMP_PROC_BIND=false
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader >"$out/device.txt" 2>&1
# One after the other: processes that share a GPU are time-sliced, and three side by side each
# ran at a third of its speed. Batch cases into one process instead (tools/experiments.sh does).
for name in "$@"; do
  "$bundle/experiments.sh" "$name" -o "/tmp/exp_$name" --end "$end" --wall-limit "$limit" >"/tmp/exp_$name.log" 2>&1
done
for name in "$@"; do
  tail -n 20 "/tmp/exp_$name.log" >"/tmp/exp_$name/log.txt"
  tar -C /tmp -czf "$out/$name.tar.gz" --exclude=checkpoint.h5 --exclude='*.tmp*' "exp_$name"
  cat "/tmp/exp_$name/experiments.csv"
done
ls -la "$out"
