#!/usr/bin/env bash
# Builds icedem (OpenMP, build/) when needed and runs the whole test suite through ctest; then
# builds the MPI variant (build-mpi/, Open MPI from tools/setup.sh --mpi: the icedem binary and the
# decomposition tests alone) and runs those (Mpi.*: 1, 2 and 3 ranks, oversubscribed on a small machine).
# Then the variant that stores the incremental bond and contact state in FP32 (build-fp32/,
# -DICEDEM_STATE_FP32=ON) runs the same suite: that option is kept only while every test passes on it.
# Last, the CPU build compiled for this machine's processor (build-native/, tools/build.sh --native)
# must give the portable build's state and loads bit for bit (tests/native_same_bits.sh).
# Extra arguments go to ctest (for example -R Restitution); ICEDEM_TEST_MPI=0 skips the MPI part,
# ICEDEM_TEST_FP32=0 the FP32 one, ICEDEM_TEST_NATIVE=0 the native one.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo/tools/build.sh" -DICEDEM_WERROR=ON
export OMP_PROC_BIND=${OMP_PROC_BIND:-false}
# ctest -j runs the tests side by side, one host thread each unless told otherwise, so they do
# not oversubscribe the cores (on 2 cores: 131 s with the default two threads each, 37-56 s
# with one). Several threads are tested explicitly (Determinism.ThreadCountChangesNothing, --threads 2).
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
(cd "$repo/build" && ctest --output-on-failure --timeout 900 -j "$(nproc)" "$@")
if [ "${ICEDEM_TEST_MPI:-1}" != 0 ]; then
  "$repo/tools/build.sh" --mpi -DICEDEM_WERROR=ON -DICEDEM_MPI_TESTS_ONLY=ON
  # Open MPI refuses to start as root unless told; the tests pass --allow-run-as-root too.
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  (cd "$repo/build-mpi" && ctest --output-on-failure --timeout 900 -R '^Mpi\.' "$@")
fi
if [ "${ICEDEM_TEST_FP32:-1}" != 0 ]; then
  "$repo/tools/build.sh" --fp32 -DICEDEM_WERROR=ON
  (cd "$repo/build-fp32" && ctest --output-on-failure --timeout 900 -j "$(nproc)" "$@")
fi
if [ "${ICEDEM_TEST_NATIVE:-1}" != 0 ]; then
  "$repo/tools/build.sh" --native -DICEDEM_WERROR=ON -DICEDEM_BUILD_TESTS=OFF
  "$repo/tests/native_same_bits.sh" "$repo/build/icedem" "$repo/build-native/icedem" "$repo"
fi
