#!/usr/bin/env bash
# Builds icedem (OpenMP, build/) when needed and runs the whole test suite through ctest.
# Extra arguments go to ctest (for example -R Restitution).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo/tools/build.sh"
export OMP_PROC_BIND=${OMP_PROC_BIND:-false}
cd "$repo/build"
ctest --output-on-failure --timeout 900 -j "$(nproc)" "$@"
