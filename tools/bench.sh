#!/usr/bin/env bash
# Throughput study with `icedem bench`: sheet sizes on this machine's backend, strong scaling over
# host threads (OpenMP), and batches of small sheets; then the PNG.
#   tools/bench.sh [-o DIR] [--quick] [--cuda]   (DIR default runs/bench; rows append to DIR/bench.csv)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=$repo/runs/bench
quick=0
build=build
while [ $# -gt 0 ]; do
  case $1 in
  -o) out=$2; shift 2 ;;
  --quick) quick=1; shift ;;
  --cuda) build=build-cuda; shift ;;
  *) echo "usage: tools/bench.sh [-o DIR] [--quick] [--cuda]" >&2; exit 2 ;;
  esac
done
if [ "$build" = build ]; then "$repo/tools/build.sh" >&2; else "$repo/tools/build.sh" --cuda >&2; fi
bin=$repo/$build/icedem
case=$repo/cases/hsva/cone_v380.toml
mkdir -p "$out"
label="$(hostname) $(date +%F)"
export OMP_PROC_BIND=false
if [ "$build" = build ]; then
  cores=$(nproc)
  sizes=1e4,1e5
  [ $quick = 1 ] || sizes=1e4,1e5,1e6
  steps=300
  # Strong scaling: the same sheets on 1, 2, 4 ... threads up to the cores.
  t=1
  while [ $t -le "$cores" ]; do
    "$bin" bench "$case" --particles $sizes --steps $steps --threads $t -o "$out" --label "$label"
    t=$((t * 2))
  done
  "$bin" bench "$case" --particles 4e4 --batch 4 --steps $steps -o "$out" --label "$label"
else
  "$bin" bench "$case" --particles 1e4 --steps 2000 -o "$out" --label "$label"
  "$bin" bench "$case" --particles 4e4 --batch 4 --steps 2000 -o "$out" --label "$label"
  "$bin" bench "$case" --particles 8e4 --batch 8 --steps 2000 -o "$out" --label "$label"
  "$bin" bench "$case" --particles 1e5,1e6,4e6 --steps 1000 -o "$out" --label "$label"
fi
/usr/bin/python3 "$repo/tools/plot_bench.py" "$out/bench.csv"
