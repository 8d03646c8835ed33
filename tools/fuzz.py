#!/usr/bin/python3
"""Fuzzes icedem's input surface: N inputs derived from the shipped cases by random mutations,
each run under a time limit, classified by how icedem ended.

    tools/fuzz.py N [--seed S] [--icedem PATH] [--out DIR] [--jobs J] [--keep]

Inputs, in turn:
  case     a shipped case (cases/**/*.toml, shrunk to a small sheet and a short run so that a
           valid variant ends fast) with one to three mutations: a key deleted, an unknown key,
           a wrong type (string, number, boolean, array, table), NaN, inf, -inf, a negative, zero
           or huge number, an empty array, the file truncated, binary garbage spliced in or the
           whole file replaced by it; one in ten is a batch of two such cases
  restart  --restart from a damaged checkpoint: truncated, garbage, a dataset of the wrong size
           or type, the format string of another version, a dataset missing
  analyze  icedem analyze on a damaged loads.h5 or loads.csv
Every input must end with status 0 (ran), 2 (bad input), 3 (unstable) or 4 (stopped by the
--wall-limit each run is given): never a signal (a crash), never past the time limit (a hang),
never 1 (an error the input checks should have named). Status 2 of a case input must leave
nothing written. Prints the count of each class and outcome; exit status 1 if any input failed.
Needs h5py (Debian's python3-h5py).
"""
import argparse
import concurrent.futures
import os
import pathlib
import random
import shutil
import subprocess
import sys
import tempfile
import tomllib

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from case_variant import dump  # noqa: E402  (the TOML writer of case variants)
WALL_LIMIT = 20  # s given to every run (--wall-limit); a run past LIMIT is a hang
LIMIT = 90


def shrink(doc):
    """A small, short version of a shipped case: a 0.3 m sheet (or the beam as it is) for 2 ms."""
    doc.setdefault("run", {})["end_time"] = 0.002
    doc["run"]["snapshot_interval"] = 0.001
    doc["run"]["progress_interval"] = 100.0
    D = doc.get("ice", {}).get("diameter", 0.032)
    if "plate" in doc:
        doc["plate"]["length"] = doc["plate"]["width"] = 6 * D
        if "structure" in doc:
            s = doc["structure"]
            s["position"] = [6.5 * D + 0.6 * s.get("waterline_diameter", 0.6) + D, 3 * D, 0.0]
    return doc


def leaves(doc, prefix=()):
    for k, v in doc.items():
        if isinstance(v, dict):
            yield from leaves(v, prefix + (k,))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, item in enumerate(v):
                yield from leaves(item, prefix + (k, i))
        else:
            yield prefix + (k,), v


def node(doc, path):
    for p in path[:-1]:
        doc = doc[p]
    return doc


def mutate_doc(doc, rng):
    paths = list(leaves(doc))
    path, value = rng.choice(paths)
    parent, key = node(doc, path), path[-1]
    kind = rng.choice(["delete", "unknown", "type", "number", "number", "number", "empty"])
    if kind == "delete":
        del parent[key]
    elif kind == "unknown":
        table = node(doc, path) if len(path) > 1 else doc
        table["fuzz_" + str(rng.randrange(1000))] = rng.choice([1, "x", True, [1.0]])
    elif kind == "type":
        parent[key] = rng.choice(["text", 7, 1.5, True, [1, 2], {"a": 1}, [], [[1.0]]])
    elif kind == "number":
        choices = [float("nan"), float("inf"), float("-inf"), 0, 0.0, -1.0, 1e300, -1e300, 1e-300, 2**63 - 1,
                   -(2**31), 1e6, 1e-12]
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            choices += [value * 1e3, -value, value * 1e-6]
        new = rng.choice(choices)
        if isinstance(value, list) and value:
            value = list(value)
            value[rng.randrange(len(value))] = new
            parent[key] = value
        else:
            parent[key] = new
    else:
        parent[key] = []
    return kind


def case_text(rng, cases):
    doc = shrink(tomllib.loads(rng.choice(cases).read_text()))
    kinds = [mutate_doc(doc, rng) for _ in range(rng.randint(1, 3))]
    text = dump(doc)
    r = rng.random()
    if r < 0.08:
        text = text[: rng.randrange(max(1, len(text)))]
        kinds.append("truncated")
    elif r < 0.14:
        at = rng.randrange(len(text))
        text = text[:at] + os.urandom(rng.randint(1, 64)).decode("latin-1") + text[at:]
        kinds.append("garbage")
    elif r < 0.17:
        text = os.urandom(rng.randint(1, 4096)).decode("latin-1")
        kinds.append("binary")
    return text, kinds


def run(cmd, cwd):
    try:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=LIMIT,
                           env=dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false"))
        return p.returncode, p.stderr.decode("latin-1")[-400:]
    except subprocess.TimeoutExpired:
        return "hang", ""


def fuzz_case(i, rng, icedem, work, cases):
    d = work / f"c{i}"
    d.mkdir()
    files, kinds = [], []
    for k in range(2 if rng.random() < 0.1 else 1):
        text, ks = case_text(rng, cases)
        f = d / f"case{k}.toml"
        f.write_text(text, encoding="latin-1")
        files.append(str(f))
        kinds += ks
    out = d / "out"
    rc, err = run([icedem, "run", *files, "-o", str(out), "-q", "--wall-limit", str(WALL_LIMIT)], d)
    ok = rc in (0, 2, 3, 4) and not (rc == 2 and out.exists())
    why = "" if ok else ("wrote output on bad input" if rc == 2 else f"status {rc}")
    return "case" + ("/batch" if len(files) > 1 else ""), kinds, rc, ok, why, err


def good_run(icedem, work):
    """A short run whose checkpoint and loads the restart and analyze inputs damage."""
    base = work / "base"
    doc = shrink(tomllib.loads((ROOT / "cases/hsva/cone_v380.toml").read_text()))
    (work / "base.toml").write_text(dump(doc))
    subprocess.run([icedem, "run", str(work / "base.toml"), "-o", str(base), "-q"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false"))
    return base


def damage_h5(path, rng):
    import h5py
    import numpy as np

    kind = rng.choice(["truncate", "garbage", "wrong_size", "wrong_type", "format", "missing", "zero"])
    data = path.read_bytes()
    if kind == "truncate":
        path.write_bytes(data[: rng.randrange(len(data))])
    elif kind == "garbage":
        at = rng.randrange(len(data))
        n = rng.randint(1, 4096)
        path.write_bytes(data[:at] + os.urandom(n) + data[at + n:])
    elif kind == "zero":
        path.write_bytes(b"")
    else:
        with h5py.File(path, "r+") as f:
            names = []
            f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
            name = rng.choice(names)
            old = f[name]
            if kind == "format" and "run/format" in f:
                name = "run/format"
            old = f[name]
            shape, dtype = old.shape, old.dtype
            del f[name]
            if kind == "missing":
                pass
            elif kind == "format":
                f.create_dataset(name, data=np.bytes_("icedem checkpoint 0"))
            elif kind == "wrong_size":
                n = max(0, (shape[0] if shape else 1) + rng.choice([-1, 1, -(shape[0] if shape else 1), 7]))
                f.create_dataset(name, data=np.zeros((n,) + tuple(shape[1:]), dtype=dtype if dtype.kind != "O" else "f8"))
            else:
                f.create_dataset(name, data=np.zeros(shape if shape else (3,), dtype="i1" if dtype.kind == "f" else "f8"))
    return kind


def fuzz_restart(i, rng, icedem, work, base):
    d = work / f"r{i}"
    shutil.copytree(base, d)
    kind = damage_h5(d / "checkpoint.h5", rng) if rng.random() < 0.8 else "loads:" + damage_h5(d / "loads.h5", rng)
    rc, err = run([icedem, "run", "--restart", str(d), "--set", "run.end_time=0.003", "-q", "--wall-limit",
                   str(WALL_LIMIT)], d)
    ok = rc in (0, 2, 3, 4)
    return "restart", [kind], rc, ok, "" if ok else f"status {rc}", err


def fuzz_analyze(i, rng, icedem, work, base):
    d = work / f"a{i}"
    d.mkdir()
    if rng.random() < 0.5:
        f = d / "loads.h5"
        shutil.copy(base / "loads.h5", f)
        kind = damage_h5(f, rng)
    else:
        f = d / "loads.csv"
        text = (base / "loads.csv").read_text()
        kind = rng.choice(["truncate", "garbage", "columns", "text"])
        if kind == "truncate":
            text = text[: rng.randrange(len(text))]
        elif kind == "garbage":
            at = rng.randrange(len(text))
            text = text[:at] + os.urandom(rng.randint(1, 256)).decode("latin-1") + text[at:]
        elif kind == "columns":
            lines = text.splitlines()
            lines[0] = ",".join(lines[0].split(",")[: rng.randrange(1, 6)])
            text = "\n".join(lines)
        else:
            text = text.replace("0", rng.choice(["nan", "x", "1e999", ""]), rng.randint(1, 50))
        f.write_text(text, encoding="latin-1")
        kind = "csv:" + kind
    rc, err = run([icedem, "analyze", str(f)], d)
    ok = rc in (0, 2)
    return "analyze", [kind], rc, ok, "" if ok else f"status {rc}", err


def main():
    ap = argparse.ArgumentParser(description="fuzz icedem's inputs")
    ap.add_argument("n", type=int)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--icedem", default=str(ROOT / "build" / "icedem"))
    ap.add_argument("--out", default=None, help="keep the failing inputs here")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    cases = sorted((ROOT / "cases").rglob("*.toml"))
    work = pathlib.Path(tempfile.mkdtemp(prefix="icedem_fuzz_"))
    base = good_run(a.icedem, work)
    master = random.Random(a.seed)
    jobs = []
    for i in range(a.n):
        rng = random.Random(master.getrandbits(64))
        r = rng.random()
        kind = "case" if r < 0.8 else ("restart" if r < 0.9 else "analyze")
        jobs.append((i, kind, rng))

    def one(job):
        i, kind, rng = job
        if kind == "case":
            return i, fuzz_case(i, rng, a.icedem, work, cases)
        if kind == "restart":
            return i, fuzz_restart(i, rng, a.icedem, work, base)
        return i, fuzz_analyze(i, rng, a.icedem, work, base)

    counts, failures = {}, []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for i, (cls, kinds, rc, ok, why, err) in pool.map(one, jobs):
            key = (cls, "ok" if ok else "FAIL", str(rc))
            counts[key] = counts.get(key, 0) + 1
            if not ok:
                failures.append((i, cls, kinds, why, err))
                if a.out:
                    dst = pathlib.Path(a.out) / f"{cls.replace('/', '_')}_{i}"
                    shutil.copytree(work / f"{cls[0]}{i}", dst, dirs_exist_ok=True)
            elif not a.out:
                shutil.rmtree(work / f"{cls[0]}{i}", ignore_errors=True)
    shutil.rmtree(work, ignore_errors=True)
    print(f"fuzz: {a.n} inputs (seed {a.seed})")
    for (cls, verdict, rc), n in sorted(counts.items()):
        print(f"  {cls:14s} {verdict:4s} status {rc:>4s}: {n}")
    for i, cls, kinds, why, err in failures[:20]:
        print(f"FAILED #{i} {cls} {kinds}: {why}\n    {err.strip()[-300:]}")
    print(f"fuzz: {len(failures)} of {a.n} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
