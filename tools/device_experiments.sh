#!/usr/bin/env bash
# Runs experiments of tools/experiments.sh in turn on one GPU node from the bundle and packs
# each case's records, summaries and snapshots (no checkpoints) into OUT/NAME_CASE.tar.gz, the
# experiment's table, log and case files into OUT/NAME.tar.gz.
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
# A pack per case (a file may be at most 16 MiB: four HSVA cases with their snapshots passed it)
# and one of the experiment's own files (its table, log and case variants).
for name in "$@"; do
  tail -n 20 "/tmp/exp_$name.log" >"/tmp/exp_$name/log.txt"
  (cd /tmp && find "exp_$name" -maxdepth 2 -type f -print0 | tar -czf "$out/$name.tar.gz" --null -T -)
  for summary in /tmp/exp_"$name"/*/*/summary.json; do
    [ -f "$summary" ] || continue
    d=$(dirname "$summary")
    rel=${d#/tmp/}
    tar -C /tmp -czf "$out/${name}_$(basename "$d").tar.gz" --exclude=checkpoint.h5 --exclude='*.tmp*' "$rel"
  done
  cat "/tmp/exp_$name/experiments.csv"
done
ls -la "$out"
