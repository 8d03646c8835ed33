#!/usr/bin/env bash
# For a node that lends its time in short calls: starts tools/segments.sh --pack PACK in the
# background (once; it outlives this script and goes on between calls), then for WAIT seconds
# copies each pack it writes into COPY_TO as soon as it is newer there, so that a call that is cut
# still hands back the last finished segment. Returns when WAIT is over or the run has ended (its
# exit status then in PACK/NAME.status, its output in PACK/NAME.log).
#   tools/segments_watch.sh WAIT PACK COPY_TO [--light] [--icedem BINARY] RUN_DIR SEG [case.toml ...]
# (--light: see segments.sh; the packs then hold the results but no checkpoint or snapshots)
# Call it again with the same arguments to keep watching.
set -uo pipefail
[ $# -ge 5 ] || { sed -n 2,9p "$0"; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
wait=$1
mkdir -p "$2" "$3"
pack=$(cd "$2" && pwd) copyTo=$(cd "$3" && pwd)
shift 3
args=("$@")
while [ "$1" = --light ] || [ "$1" = --icedem ]; do [ "$1" = --light ] && shift || shift 2; done
name=$(basename "$1")
status=$pack/$name.status pidFile=$pack/$name.pid
running() { [ -f "$pidFile" ] && kill -0 "$(cat "$pidFile")" 2>/dev/null; }
if [ ! -f "$status" ] && ! running; then
  setsid nohup bash -c 'echo $$ > "$0"; log=$1 status=$2; shift 2; "$@" > "$log" 2>&1; echo $? > "$status"' \
    "$pidFile" "$pack/$name.log" "$status" "$here/segments.sh" --pack "$pack" "${args[@]}" </dev/null >/dev/null 2>&1 &
  echo "segments_watch.sh: started $name at $(date +%T)"
fi
copy() {
  [ "$pack" = "$copyTo" ] && return
  for f in "$pack/$name".*; do
    [ -f "$f" ] || continue
    case $f in *.tmp | *.pid) continue ;; esac
    t=$copyTo/$(basename "$f")
    if [ ! -f "$t" ] || [ "$f" -nt "$t" ]; then cp -p "$f" "$t"; fi
  done
}
t0=$(date +%s)
while [ $(($(date +%s) - t0)) -lt "$wait" ] && [ ! -f "$status" ]; do
  copy
  sleep 5
done
copy
grep -v '^  \|OMP' "$pack/$name.log" 2>/dev/null | tail -3
[ -f "$status" ] && echo "segments_watch.sh: $name ended with status $(cat "$status")"
exit 0
