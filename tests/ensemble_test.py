#!/usr/bin/env python3
"""tools/ensemble.sh on cases/hsva/cone_short.toml, two members.

1. To its end (3 ms): each member's case has the structure moved across the flow by
   (m - (K-1)/2) * offset and nothing else changed; both members run as one batch, each writes
   its summary, and the spread is printed over the two members with the simulated time reached.
2. Stopped by --wall-limit long before its end (0.4 s would take a minute or more on one thread):
   the run exits with status 4, the members' summaries are there, and the spread is printed all
   the same, with the simulated time the batch reached.

    ensemble_test.py SOURCE_DIR ICEDEM
"""
import json
import os
import re
import subprocess
import sys
import tempfile

POSITION = re.compile(r"^position\s*=\s*\[([^,\]]+),([^,\]]+),([^\]]+)\]", re.M)


def structure_position(text):
    hit = POSITION.search(text, text.index("[structure]"))
    return [float(v) for v in hit.groups()], text[: hit.start()] + text[hit.end():]


def run(source, icedem, out, *extra):
    cmd = ["bash", os.path.join(source, "tools", "ensemble.sh"), os.path.join(source, "cases", "hsva", "cone_short.toml"),
           "-k", "2", "--offset", "2e-6", "-o", out, "--icedem", icedem, "-q", "--set", "run.snapshot_interval=0",
           "--threads", "1", *extra]
    env = dict(os.environ, OMP_PROC_BIND="false")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    return p.returncode, p.stdout, p.stderr


def summaries(out):
    runs = os.path.join(out, "runs")
    return [json.load(open(os.path.join(runs, d, "summary.json"))) for d in sorted(os.listdir(runs))
            if os.path.isfile(os.path.join(runs, d, "summary.json"))]


def check(cond, what):
    if not cond:
        print("FAIL:", what)
        sys.exit(1)


def main(source, icedem):
    base_text = open(os.path.join(source, "cases", "hsva", "cone_short.toml")).read()
    (bx, by, bz), base_rest = structure_position(base_text)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "to_end")
        rc, stdout, stderr = run(source, icedem, out, "--set", "run.end_time=0.003")
        check(rc == 0, f"the ensemble to its end exits 0 (got {rc}: {stderr[-2000:]})")
        for m, dy in ((0, -1e-6), (1, 1e-6)):
            text = open(os.path.join(out, "members", f"cone_short_m{m}.toml")).read()
            (x, y, z), rest = structure_position(text)
            check((x, z) == (bx, bz) and abs(y - (by + dy)) < 1e-12,
                  f"member {m} sits at y = {y!r}, expected {by + dy!r}, x and z unchanged")
            check(rest == base_rest, f"member {m}'s case differs from the case elsewhere than the position")
        rows = summaries(out)
        check(len(rows) == 2, f"two summaries (got {len(rows)})")
        check(all(abs(r["simulated_time_s"] - 0.003) < 1e-5 for r in rows), "both members reach 3 ms")
        check("2 members" in stdout and "simulated 0.003" in stdout, f"spread header:\n{stdout}")
        check(re.search(r"^bonds_intact\s+min\s+\d+\s+max\s+\d+", stdout, re.M) is not None,
              f"the intact bonds' spread line:\n{stdout}")

        out = os.path.join(tmp, "stopped")
        rc, stdout, stderr = run(source, icedem, out, "--wall-limit", "3")
        check(rc == 4, f"a batch stopped by --wall-limit exits 4 (got {rc}: {stderr[-2000:]})")
        rows = summaries(out)
        check(len(rows) == 2, f"two summaries after the stop (got {len(rows)})")
        reached = rows[0]["simulated_time_s"]
        check(0.0 < reached < 0.4, f"the stop comes before the end (reached {reached} s)")
        check("2 members" in stdout and f"simulated {reached:.4g}" in stdout,
              f"the spread printed after the stop, with the time reached ({reached:.4g} s):\n{stdout}")
        check(os.path.isfile(os.path.join(out, "runs", "checkpoint.h5")), "the stopped batch left its checkpoint")
    print("ensemble.sh: members offset, spread printed at the end and after a wall-limit stop")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2])
