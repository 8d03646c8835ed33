#!/usr/bin/env bash
# The CPU build compiled for this machine's processor (tools/build.sh --native) against the
# portable build: the shrunk HSVA regression case of tests/HsvaTest.cpp (the cone breaking a
# 0.6 m x 0.8 m sheet, 0.06 s, 19 054 steps, bonds breaking, one thread) must end in the same
# state bit for bit (positions, velocities, spins, forces, intact bonds:
# tools/compare_checkpoints.py at tolerance 0) and write the same load records.
#   tests/native_same_bits.sh PORTABLE_ICEDEM NATIVE_ICEDEM SOURCE_DIR
set -euo pipefail
[ $# -eq 3 ] || { sed -n 2,7p "$0" >&2; exit 2; }
portable=$1 native=$2 source=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
shrink=(--set plate.length=0.6 --set plate.width=0.8 --set "structure.position=[0.906,0.4,0.0]"
  --set run.end_time=0.06 --set run.snapshot_interval=0 --threads 1 -q)
for b in portable native; do
  OMP_PROC_BIND=false "${!b}" run "$source/cases/hsva/cone_v380.toml" "${shrink[@]}" -o "$work/$b"
done
/usr/bin/python3 "$source/tools/compare_checkpoints.py" "$work/portable/checkpoint.h5" "$work/native/checkpoint.h5"
cmp "$work/portable/loads.csv" "$work/native/loads.csv"
echo "native_same_bits: the native build gives the portable build's state and loads bit for bit"
