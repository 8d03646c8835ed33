#!/usr/bin/python3
"""Compares the particle state of two icedem checkpoints particle by particle (matched by id):
positions, velocities, spins, forces and the intact flags of the bonds. A checkpoint written on
any number of MPI ranks holds the same arrays, so a run on 1 and on 2 ranks can be compared.

    tools/compare_checkpoints.py A/checkpoint.h5 B/checkpoint.h5 [--tolerance REL]

Prints the largest difference of each array; exit 0 when every difference is within the
tolerance (default 0: bit for bit), 1 otherwise."""
import argparse
import sys

import h5py
import numpy as np


def state(path):
    with h5py.File(path, "r") as f:
        e = f["engine"]
        ids = np.asarray(e["id"][...]).astype(np.int64)
        order = np.argsort(ids)
        n = len(ids)
        out = {}
        for name in ("x", "v", "w", "f", "t"):
            out[name] = np.asarray(e[name][...]).reshape(n, 3)[order]
        intact = np.asarray(e["bond_intact"][...]).reshape(n, -1)[order]
        out["bonds_intact"] = intact.sum(axis=1).astype(float)
        out["time"] = np.asarray(e["scalars"][...])[:1]
        out["steps"] = np.asarray(e["counters"][...])[:1].astype(float)
        return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--tolerance", type=float, default=0.0, help="relative tolerance (0: bit for bit)")
    args = ap.parse_args()
    A, B = state(args.a), state(args.b)
    ok = True
    for name in A:
        if A[name].shape != B[name].shape:
            print(f"{name}: shapes differ {A[name].shape} vs {B[name].shape}")
            ok = False
            continue
        diff = np.abs(A[name] - B[name])
        scale = max(np.abs(A[name]).max(), 1e-300)
        rel = diff.max() / scale
        same = args.tolerance == 0 and np.array_equal(A[name], B[name])
        good = same or (args.tolerance > 0 and rel <= args.tolerance)
        ok = ok and good
        print(f"{name:13s} max |a-b| = {diff.max():.3e}  relative {rel:.3e}  {'ok' if good else 'DIFFERS'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
