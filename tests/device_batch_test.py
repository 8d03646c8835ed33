#!/usr/bin/env python3
"""tools/device_batch.sh on a CPU, through a bundle folder whose icedem.sh runs the given binary.

The case is the shrunk HSVA regression sheet (0.6 m x 0.8 m, the cone breaking it) for 0.25 s
with a snapshot every 0.05 s, one thread.

1. Stopped by its wall limit (2 s, a fraction of the run): exit status 4; OUT holds the case's
   pack, its snapshots' pack and the checkpoint, each cut into pieces no larger than the piece
   size (ICEDEM_BATCH_PIECE=20K), so that every file is one the device tool brings back.
2. The run folder removed (a fresh node), the call again with --from the first call's folder:
   the run is unpacked from the pieces and goes on from the checkpoint to its end (status 0).
3. The same case run whole in one call: its records and snapshots are those of the run in two
   calls bit for bit, and the summary's steps and F0 are the same.

    device_batch_test.py SOURCE_DIR ICEDEM
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

PIECE = 20 * 1024


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def same_h5(a, b):
    da, db = datasets(a), datasets(b)
    if sorted(da) != sorted(db):
        return False, f"datasets differ: {sorted(set(da) ^ set(db))}"
    for k in da:
        if not np.array_equal(da[k], db[k]):
            return False, f"dataset {k} differs"
    return True, ""


def main():
    source, icedem = sys.argv[1], os.path.abspath(sys.argv[2])
    script = os.path.join(source, "tools", "device_batch.sh")
    failures = []

    def check(ok, what):
        print(("ok    " if ok else "FAIL  ") + what)
        if not ok:
            failures.append(what)

    with tempfile.TemporaryDirectory() as work:
        bundle = os.path.join(work, "bundle")
        os.makedirs(os.path.join(bundle, "cases"))
        with open(os.path.join(bundle, "icedem.sh"), "w") as f:
            f.write(f'#!/usr/bin/env bash\nexec "{icedem}" "$@" --threads 1\n')
        os.chmod(os.path.join(bundle, "icedem.sh"), 0o755)
        # The shrunk sheet's resolved case from a run of one step, then its length of run set.
        seed = os.path.join(work, "seed")
        subprocess.run([icedem, "run", os.path.join(source, "cases", "hsva", "cone_v380.toml"), "--set",
                        "plate.length=0.6", "--set", "plate.width=0.8", "--set", "structure.position=[0.906,0.4,0.0]",
                        "--set", "run.end_time=1e-5", "--set", "run.snapshot_interval=0.05", "--threads", "1", "-q",
                        "-o", seed], check=True, env=dict(os.environ, OMP_PROC_BIND="false"), capture_output=True)
        text = open(os.path.join(seed, "case.resolved.toml")).read()
        text, n = re.subn(r"^end_time\s*=.*$", "end_time = 0.25", text, count=1, flags=re.M)
        check(n == 1, "the case's end_time set")
        text = text[: text.index("[derived]")] if "[derived]" in text else text
        with open(os.path.join(bundle, "cases", "shrunk.toml"), "w") as f:
            f.write(text)

        name = f"icedem_device_batch_test_{os.getpid()}"
        run_dir = os.path.join("/tmp", name)
        env = dict(os.environ, OMP_PROC_BIND="false", ICEDEM_BATCH_PIECE="20K")

        def call(out, limit, *extra, run_name=name):
            os.makedirs(out, exist_ok=True)
            p = subprocess.run(["bash", script, *extra, bundle, out, run_name, str(limit), "cases/shrunk.toml"],
                               capture_output=True, text=True, env=env, timeout=600)
            return p.returncode, p.stdout + p.stderr

        try:
            out1, out2, out3 = (os.path.join(work, d) for d in ("out1", "out2", "out3"))
            rc, log = call(out1, 2)
            check(rc == 4, f"a call stopped by its wall limit exits 4 (got {rc})")
            files = sorted(os.listdir(out1))
            check(all(os.path.getsize(os.path.join(out1, f)) <= PIECE for f in files),
                  f"no file over the piece size: {[(f, os.path.getsize(os.path.join(out1, f))) for f in files]}")
            for base in (f"{name}.tar.gz", f"{name}_snap.tar.gz", f"{name}_checkpoint.h5.xz"):
                check(base in files or f"{base}.aa" in files, f"{base} there, whole or in pieces")
            check(any(f.endswith(".ab") for f in files), "at least one file cut into pieces")
            first = json.load(open(os.path.join(run_dir, "summary.json")))
            check(first["status"] == "interrupted" and 0 < first["simulated_time_s"] < 0.25,
                  f"the first call stopped part way ({first['status']} at {first['simulated_time_s']} s)")

            shutil.rmtree(run_dir)
            rc, log = call(out2, 600, "--from", out1)
            check(rc == 0, f"the call from the pieces runs to the end (got {rc})")
            check("unpacking" in log and "continuing" in log, "it unpacked the run and went on from the checkpoint")
            two = json.load(open(os.path.join(run_dir, "summary.json")))
            check(two["status"] == "completed" and len(two.get("segments", [])) == 2,
                  f"completed in two segments ({two['status']}, {len(two.get('segments', []))})")
            check(not any("checkpoint" in f for f in os.listdir(out2)), "no checkpoint packed for a completed run")

            whole_name = name + "_whole"
            rc, log = call(out3, 600, run_name=whole_name)
            check(rc == 0, f"the whole run in one call (got {rc})")
            whole_dir = os.path.join("/tmp", whole_name)
            whole = json.load(open(os.path.join(whole_dir, "summary.json")))
            check(whole["steps"] == two["steps"] and whole["F0_N"] == two["F0_N"],
                  f"the same steps and F0 ({whole['steps']} / {two['steps']}, {whole['F0_N']} / {two['F0_N']})")
            for f in ("loads.h5", "snapshots.h5"):
                ok, why = same_h5(os.path.join(whole_dir, f), os.path.join(run_dir, f))
                check(ok, f"{f} of the run in two calls is the whole run's bit for bit {why}")
        finally:
            for d in (run_dir, run_dir + "_whole"):
                shutil.rmtree(d, ignore_errors=True)
                if os.path.exists(d + ".log"):
                    os.remove(d + ".log")
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("device_batch_test: all checks passed")


if __name__ == "__main__":
    main()
