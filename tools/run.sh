#!/usr/bin/env bash
# Builds icedem (OpenMP, build/) when needed and runs the main job: `icedem run` on the default
# case, or on the case file given. Every argument passes through to `icedem run`:
#   tools/run.sh                                  default case, output in runs/<case>/
#   tools/run.sh cases/other.toml -o out --set run.end_time=0.02
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
default_case=$repo/cases/hsva/cone_short.toml
"$repo/tools/build.sh" >&2
has_case=0
for arg in "$@"; do
  case $arg in *.toml) has_case=1 ;; esac
done
export OMP_PROC_BIND=${OMP_PROC_BIND:-spread} OMP_PLACES=${OMP_PLACES:-threads}
if [ $has_case -eq 1 ]; then
  exec "$repo/build/icedem" run "$@"
fi
exec "$repo/build/icedem" run "$default_case" "$@"
