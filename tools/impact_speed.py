#!/usr/bin/env python3
"""Experiment E4: the critical speed at which the first contact of a bonded sheet's edge with the
cone breaks bonds, against v sqrt(m K_n), the force a sphere of mass m meeting a contact of
stiffness K_n at speed v brings to it.

For each ice (HSVA model ice: cases/hsva/cone_v380.toml; Bohai sea ice: cases/bohai/upward.toml)
a small sheet meets the cone 1 mm from first contact at speed v; a bond that breaks within WINDOW
(default 2 ms) of the first load on the cone counts as broken by the impact (the sheet has then
moved v x 2 ms, too little to bend it to failure at low speeds). The speed is bisected between a
speed that breaks none and one that breaks some. Prints per ice the critical speed v_c, the force
v_c sqrt(m K_n), and the bond's capacities in tension (sigma_b A) and in bending at the edge
(sigma_b I / (R D), a moment over one diameter's lever).

    tools/impact_speed.py [--icedem PATH] [--window S] [--out DIR] [--set key=value ...]
"""
import argparse
import csv
import math
import pathlib
import subprocess
import tempfile
import tomllib

HERE = pathlib.Path(__file__).resolve().parent
ICES = {
    # name: (case, plate length, plate width, cone x clear of the sheet, cone y, towed)
    "hsva": ("cases/hsva/cone_v380.toml", 0.6, 0.8, 0.922, 0.4, True),
    "bohai": ("cases/bohai/upward.toml", 3.0, 3.0, 4.85, 1.5, False),
}


def run(icedem, ice, v, window, out, extra, x=None, end=None):
    case, length, width, x0, y, towed = ICES[ice]
    x = x0 if x is None else x
    end = 0.0015 / v + window + 0.002 if end is None else end
    sets = [f"plate.length={length}", f"plate.width={width}", f"structure.position=[{x}, {y}, 0.0]",
            f"run.end_time={end}", "run.snapshot_interval=0", "run.checkpoint_interval=0"]
    if towed:
        sets.append(f"structure.velocity=[{-v}, 0.0, 0.0]")
    else:
        sets += [f"plate.drive_velocity=[{v}, 0.0, 0.0]", f"water.current=[{v}, 0.0, 0.0]"]
    sets += extra
    folder = out / f"{ice}_v{v:.5f}"
    cmd = [icedem, "run", str(HERE.parent / case), "-o", str(folder), "-q"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(folder / "loads.csv") as f:
        rows = list(csv.DictReader(f))
    first = next((r for r in rows if abs(float(r["structure_Fx_N"])) > 0.0), None)
    if first is None:
        return None
    t0, intact0 = float(first["time_s"]), float(rows[0]["bonds_intact"])
    if window is None:
        return t0
    later = [r for r in rows if float(r["time_s"]) <= t0 + window]
    return intact0 - float(later[-1]["bonds_intact"])


def capacities(ice):
    with open(HERE.parent / ICES[ice][0], "rb") as f:
        c = tomllib.load(f)
    D, rho, kn = c["ice"]["diameter"], c["ice"]["density"], c["ice"]["kn"]
    sigma = c["bond"]["sigma_b_max"]
    if "salinity" in c["bond"]:
        vb = c["bond"]["salinity"] * (0.532 + 49.185 / abs(c["bond"]["temperature"])) / 1000.0
        sigma *= math.exp(-4.29 * math.sqrt(vb))
    R = D / 2
    m = rho * math.pi * D**3 / 6
    A, I = math.pi * R**2, math.pi * R**4 / 4
    return {"m": m, "sqrt_mK": math.sqrt(m * kn), "tension": sigma * A, "edge_bending": sigma * I / R / D}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--icedem", default=str(HERE.parent / "build" / "icedem"))
    ap.add_argument("--window", type=float, default=0.002)
    ap.add_argument("--out", default=None)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    out = pathlib.Path(a.out or tempfile.mkdtemp(prefix="impact_speed_"))
    for ice in list(ICES):
        # The cone 1 mm from first contact: the gap measured at 0.5 m/s, then the cone moved in.
        t1 = run(a.icedem, ice, 0.5, None, out, a.set, end=0.5)
        case, length, width, x0, y, towed = ICES[ice]
        gap = 0.5 * t1
        ICES[ice] = (case, length, width, x0 - gap + 0.001, y, towed)
        print(f"{ice}: first contact {gap * 1e3:.1f} mm from the start; the cone moved to 1 mm")
        lo, hi = 0.0, None
        v = 0.4
        tried = []
        for _ in range(9):
            broken = run(a.icedem, ice, v, a.window, out, a.set)
            tried.append((v, broken))
            if broken is None:
                break
            if broken > 0:
                hi = v
            else:
                lo = v
            v = 0.5 * (lo + hi) if hi is not None else 2.0 * v
            if hi is not None and hi - lo < 0.02 * hi:
                break
        cap = capacities(ice)
        trail = ", ".join(f"{v:.4g} m/s: {b:g}" if b is not None else f"{v:.4g} m/s: no contact" for v, b in tried)
        print(f"{ice}: bonds broken within {a.window * 1e3:g} ms of first contact: {trail}")
        if hi is None:
            print(f"{ice}: no bond broken up to {lo:.4g} m/s")
            continue
        vc = 0.5 * (lo + hi)
        print(f"{ice}: v_c = {vc:.4g} m/s (between {lo:.4g} and {hi:.4g}); v_c sqrt(m K_n) = "
              f"{vc * cap['sqrt_mK']:.4g} N; bond capacity in tension {cap['tension']:.4g} N, "
              f"in edge bending {cap['edge_bending']:.4g} N; sqrt(m K_n) = {cap['sqrt_mK']:.4g} N s/m")


if __name__ == "__main__":
    main()
