#!/usr/bin/env bash
# Configures and builds icedem: OpenMP into build/ (default) or, with --cuda, CUDA (sm_90) into
# build-cuda/; --mpi adds the MPI domain decomposition (build-mpi/, or build-cuda-mpi/ with
# --cuda); --fp32 stores the incremental bond and contact state in FP32 (-DICEDEM_STATE_FP32=ON,
# the folder's name ends in -fp32); --native compiles the CPU build for this machine's processor
# (-DICEDEM_NATIVE=ON, build-native/; the same results bit for bit, tools/test.sh checks it). Runs
# tools/setup.sh first (cached), so a fresh clone needs nothing else.
# A Kokkos named by the environment variable Kokkos_ROOT is used instead of the project's own.
#   tools/build.sh [--cuda] [--mpi] [--fp32] [--native] [extra cmake -D options]
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${ICEDEM_CACHE:-$repo/.cache}
flavour=openmp
mpi=0
fp32=0
native=0
extra=()
for arg in "$@"; do
  case $arg in
  --cuda) flavour=cuda ;;
  --mpi) mpi=1 ;;
  --fp32) fp32=1 ;;
  --native) native=1 ;;
  -D*) extra+=("$arg") ;;
  *)
    echo "build.sh: unknown option '$arg' (allowed: --cuda, --mpi, --fp32, --native, -D<cmake option>)" >&2
    exit 2
    ;;
  esac
done

if [ $flavour = cuda ]; then
  "$repo/tools/setup.sh" --cuda --no-project-build
  builddir=$repo/build-cuda
  export PATH=/usr/local/cuda/bin:$PATH
  kokkos=${Kokkos_ROOT:-$cache/kokkos-cuda}
  # nvcc_wrapper as the C++ compiler: from the Kokkos install (or its source tree).
  wrapper=$kokkos/bin/nvcc_wrapper
  [ -x "$wrapper" ] || wrapper=$cache/kokkos-3.4.01-src/bin/nvcc_wrapper
  compiler=(-DCMAKE_CXX_COMPILER="$wrapper")
else
  "$repo/tools/setup.sh"
  builddir=$repo/build
  kokkos=${Kokkos_ROOT:-$cache/kokkos-openmp}
  compiler=()
fi

if [ $mpi -eq 1 ]; then
  "$repo/tools/setup.sh" --mpi --no-project-build
  builddir=$builddir-mpi
  extra+=(-DICEDEM_ENABLE_MPI=ON)
fi
if [ $fp32 -eq 1 ]; then
  builddir=$builddir-fp32
  extra+=(-DICEDEM_STATE_FP32=ON)
fi
if [ $native -eq 1 ]; then
  if [ $flavour = cuda ]; then
    echo "build.sh: --native is for the CPU build" >&2
    exit 2
  fi
  builddir=$builddir-native
  extra+=(-DICEDEM_NATIVE=ON)
fi

if [ ! -f "$builddir/CMakeCache.txt" ]; then
  cmake -S "$repo" -B "$builddir" -DCMAKE_BUILD_TYPE=Release -DKokkos_ROOT="$kokkos" "${compiler[@]}" "${extra[@]}"
elif [ ${#extra[@]} -gt 0 ]; then
  cmake "$builddir" "${extra[@]}"
fi
cmake --build "$builddir" -j "$(nproc)"
