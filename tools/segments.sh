#!/usr/bin/env bash
# Runs a case (or a batch) to its end in segments of SEG seconds of wall time, each one stopping
# with a checkpoint and the next continuing from it, so that a long run fits jobs with a wall-time
# limit, and survives the loss of a node up to its last segment. With --pack DIR, every segment
# also leaves the run folder packed in DIR (one archive for the top folder, one per case), and a
# run folder missing at the start is unpacked from there. --light leaves checkpoint.h5 and
# snapshots.h5 out of the packs (for runs too large to carry: the results come back, but only the
# node holding the run folder can continue it).
#   tools/segments.sh [--pack DIR] [--light] [--icedem BINARY] RUN_DIR SEG [case.toml ...]
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
icedem=$repo/build/icedem pack="" light=()
while [ $# -gt 0 ]; do
  case $1 in
  --pack) pack=$(cd "$2" && pwd); shift 2 ;;
  --light) light=(--exclude=checkpoint.h5 --exclude=snapshots.h5); shift ;;
  --icedem) icedem=$2; shift 2 ;;
  *) break ;;
  esac
done
[ $# -ge 2 ] || { sed -n 2,9p "$0"; exit 2; }
run=$1 seg=$2; shift 2
mkdir -p "$(dirname "$run")"
name=$(basename "$run") parent=$(cd "$(dirname "$run")" && pwd)
if [ -n "$pack" ] && [ ! -d "$run" ] && ls "$pack/$name".*.tgz >/dev/null 2>&1; then
  for f in "$pack/$name".*.tgz; do tar xzf "$f" -C "$parent"; done
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
last=""
while true; do
  if [ -f "$run/checkpoint.h5" ]; then
    set +e
    "$icedem" run --restart "$run" --wall-limit "$seg" 2>&1 | tee "$log"
    rc=${PIPESTATUS[0]}
    set -e
  else
    [ $# -gt 0 ] || { echo "segments.sh: $run has no checkpoint and no case was given" >&2; exit 2; }
    set +e
    "$icedem" run "$@" -o "$run" --wall-limit "$seg" 2>&1 | tee "$log"
    rc=${PIPESTATUS[0]}
    set -e
  fi
  # The wall limit counts the set-up too: a segment shorter than the set-up makes no progress.
  step=$(sed -n 's/.*interrupted at step \([0-9]*\).*/\1/p' "$log" | tail -1)
  if [ $rc -eq 4 ] && [ -n "$step" ] && [ "$step" = "$last" ]; then
    echo "segments.sh: two segments in a row stopped at step $step: $seg s is shorter than the set-up" >&2
    exit 4
  fi
  last=$step
  if [ -n "$pack" ]; then
    (cd "$parent" && tar czf "$pack/$name.top.tmp" "${light[@]}" --exclude="$name/*/*" "$name" && mv "$pack/$name.top.tmp" "$pack/$name.top.tgz"
     for d in "$name"/*/; do [ -d "$d" ] || continue; c=$(basename "$d")
       tar czf "$pack/$name.$c.tmp" "${light[@]}" "$name/$c" && mv "$pack/$name.$c.tmp" "$pack/$name.$c.tgz"; done)
  fi
  echo "segments.sh: segment ended with status $rc at $(date +%T)" >&2
  [ $rc -eq 4 ] || exit $rc # 4: stopped at the wall-time limit with a checkpoint; 0: finished
done
