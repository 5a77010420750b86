#!/usr/bin/env /usr/bin/python3
"""Where the leaflet's coupling fails: the paper's scene at the leaflet test's resolution
(fluid 1 mm, leaflet 0.25 mm), run to --end for each leaflet density (a multiple of Table I's
1056 kg/m^3, the fluid's being 1050) and each CFL number, and a table of how far each got:
the outcome, the time and fluid step it stopped at with the solver's diagnosis, and the fluid
particles that crossed the leaflet and those put back out of it (method.no_penetration). A first cut of the stability map (issue 3: "sweep
rho_s/rho_f to find where a scheme fails"; solver-notes: the added-mass ratio).

  /usr/bin/python3 tests/bench/coupling_stability.py [--exe build/solver/mitralsph]
      [--ratios 0.5 1 1.5 2] [--cfl 0.2 0.05 0.02] [--end 0.06] [--passes 1 2] [--out DIR]

--passes: method.coupling_passes of each run (default: the scene default's), the grid
repeated for each.

Writes DIR/coupling_stability.json (every run's numbers) and prints a markdown table. Each
run takes seconds (it stops early where it fails); the default grid about a minute.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SUMMARY = re.compile(r"(\d+) particles, (\d+) steps, t = ([0-9.eE+-]+) s")
CROSSED = re.compile(r"(\d+) fluid particles crossed")
PUT_BACK = re.compile(r"(\d+) put back out of one")


def scene(ratio, cfl, end, passes=None):
    with open(os.path.join(ROOT, "api", "examples", "default.json")) as f:
        bodies = json.load(f)["bodies"]
    bodies[0]["dx"] = 2.5e-4
    bodies[0]["material"]["density"] *= ratio
    s = {"resolution": {"dx": 1e-3}, "bodies": bodies,
         "time": {"end": end, "output_interval": end / 6, "cfl": cfl}}
    if passes is not None:
        s["method"] = {"coupling_passes": passes}
    return s


def run(exe, ratio, cfl, end, out, passes=None):
    path = os.path.join(out, "rho%g_cfl%g%s.json" % (
        ratio, cfl, "" if passes is None else "_passes%d" % passes))
    with open(path, "w") as f:
        json.dump(scene(ratio, cfl, end, passes), f)
    t0 = time.time()
    p = subprocess.run([exe, "run", path, "-o", path[:-5] + ".h5", "--threads", "1"],
                       capture_output=True, text=True)
    text = p.stdout + p.stderr
    m, c, b = SUMMARY.search(text), CROSSED.search(text), PUT_BACK.search(text)
    reason = re.search(r'"message": "([^"]*)"', text)
    return {"density_ratio": ratio, "cfl": cfl, "coupling_passes": passes, "end": end,
            "finished": p.returncode == 0,
            "exit_code": p.returncode, "t_reached": float(m.group(3)) if m else None,
            "fluid_steps": int(m.group(2)) if m else None,
            "crossings": int(c.group(1)) if c else None,
            "put_back": int(b.group(1)) if b else None,
            "diagnosis": reason.group(1) if reason else None, "wall_s": time.time() - t0}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "solver", "mitralsph"))
    ap.add_argument("--ratios", type=float, nargs="+", default=[0.5, 1, 1.5, 2])
    ap.add_argument("--cfl", type=float, nargs="+", default=[0.2, 0.05, 0.02])
    ap.add_argument("--end", type=float, default=0.06)
    ap.add_argument("--passes", type=int, nargs="+", default=[None])
    ap.add_argument("--out", default=tempfile.mkdtemp(prefix="mitralsph_coupling_"))
    a = ap.parse_args()
    if not os.path.exists(a.exe):
        sys.exit("needs %s (build first, or pass --exe)" % a.exe)
    os.makedirs(a.out, exist_ok=True)
    rows = [run(a.exe, r, c, a.end, a.out, k) for k in a.passes for r in a.ratios for c in a.cfl]
    with open(os.path.join(a.out, "coupling_stability.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print("| passes | rho_s / Table I | CFL | reached t (s) | fluid steps | crossings | put back "
          "| outcome |")
    print("|---:|---:|---:|---:|---:|---:|---:|---|")
    for r in rows:
        print("| %s | %g | %g | %s | %s | %s | %s | %s |" % (
            "default" if r["coupling_passes"] is None else r["coupling_passes"],
            r["density_ratio"], r["cfl"], r["t_reached"], r["fluid_steps"], r["crossings"],
            r["put_back"],
            "finished" if r["finished"] else (r["diagnosis"] or "exit %d" % r["exit_code"])))
    print("results: %s" % os.path.join(a.out, "coupling_stability.json"))


if __name__ == "__main__":
    main()
