#!/usr/bin/env bash
# Weak and strong scaling of the MPI decomposition with `icedem bench` (the HSVA sheet broken by
# the cone), appended to DIR/bench.csv (column `ranks`) and drawn by tools/plot_bench.py.
#   tools/bench_mpi.sh [--cuda] [--ranks 1,2,4] [--per-rank N] [--steps S] [-o DIR]
# CPU (default): build-mpi/, one OpenMP thread per rank. --cuda: build-cuda-mpi/, one GPU per rank.
# Weak: N particles per rank (default 5e4 on CPUs, 4e6 on GPUs); strong: N x (largest rank count)
# particles on every rank count.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cuda=0
ranks=1,2
perRank=
steps=400
outDir=$repo/runs/bench_mpi
while [ $# -gt 0 ]; do
  case $1 in
  --cuda) cuda=1 ;;
  --ranks) ranks=$2; shift ;;
  --per-rank) perRank=$2; shift ;;
  --steps) steps=$2; shift ;;
  -o) outDir=$2; shift ;;
  *) echo "bench_mpi.sh: unknown option '$1' (allowed: --cuda, --ranks LIST, --per-rank N, --steps S, -o DIR)" >&2; exit 2 ;;
  esac
  shift
done
if [ $cuda -eq 1 ]; then
  "$repo/tools/build.sh" --cuda --mpi >&2
  bin=$repo/build-cuda-mpi/icedem
  perRank=${perRank:-4e6}
  threads=()
  label="$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1), CUDA + MPI, $(date +%F)"
else
  "$repo/tools/build.sh" --mpi >&2
  bin=$repo/build-mpi/icedem
  perRank=${perRank:-5e4}
  threads=(--threads 1)
  label="$(nproc) cores, OpenMP + MPI (1 thread per rank), $(date +%F)"
fi
export OMP_PROC_BIND=${OMP_PROC_BIND:-false} OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
largest=$(tr ',' '\n' <<<"$ranks" | sort -n | tail -1)
strongN=$(python3 -c "print(int(float('$perRank') * $largest))")
for p in ${ranks//,/ }; do
  weakN=$(python3 -c "print(int(float('$perRank') * $p))")
  for n in $weakN $strongN; do
    mpirun --oversubscribe -np "$p" -x OMP_PROC_BIND "$bin" bench --particles "$n" --steps "$steps" --warmup 300 \
      "${threads[@]}" -o "$outDir" --label "$label" | grep -v '^backend' || exit 1
    [ "$weakN" = "$strongN" ] && break
  done
done
echo "bench_mpi.sh: rows appended to $outDir/bench.csv (weak: $perRank per rank; strong: $strongN)"
