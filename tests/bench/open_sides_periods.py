#!/usr/bin/env /usr/bin/python3
"""Several periods of the paper's case at the leaflet test's resolution, where the open sides
meet the reversed flow (issue 3): how far each run gets at each CFL number, where and why it
stopped, per period the tip's swing and the mid-channel flow rate against the inflow, and the
largest density error of the fluid in the open sides' exchange layers (within 2h of them; a run
stops above 20% there, 10% elsewhere).

  /usr/bin/python3 tests/bench/open_sides_periods.py --exe build/solver/mitralsph \\
      [--periods 3] [--cfl 0.18 0.19 0.2 0.21 0.22] [--no-sponge] [--length 0.29] [--jobs 2]

The scene is the default one with the fluid at 1 mm and the leaflet at 0.25 mm (2 across),
outputs every 0.05 s; `--no-sponge` removes the inlet's sponge layer (`domain.left.sponge`),
`--length` sets the channel's length (`domain.length`, default the scene's 0.19 m; the probes
stay where they are).
One thread per run, `--jobs` runs at once. Writes tests/bench/results/open_sides_periods.json
(or --out). Needs Debian's python3-h5py and python3-numpy.
"""
import argparse
import json
import os
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

import paper_case as pc

HERE = os.path.dirname(os.path.abspath(__file__))


def scene(cfl, periods, sponge, length=None):
    with open(os.path.join(pc.ROOT, "api", "examples", "default.json")) as f:
        s = json.load(f)
    s["bodies"][0]["dx"] = 2.5e-4
    s["resolution"]["dx"] = 1e-3
    s["time"].update(end=periods * s["domain"]["left"]["velocity"]["period"],
                     output_interval=0.05, cfl=cfl)
    if not sponge:
        s["domain"]["left"].pop("sponge", None)
    if length is not None:
        s["domain"]["length"] = length
    return s


def flow_rate_error(h5, T, amplitude, height):
    """Per period: the largest and the rms |Q_mid - Q_in| in % of the peak inflow."""
    with h5py.File(h5, "r") as f:
        t, q = f["probes/mid_channel/time"][()], f["probes/mid_channel/flow_rate"][()]
    err = np.abs(q - amplitude * np.sin(2 * np.pi * t / T) * height) / (amplitude * height)
    rows = []
    for k in range(int(np.ceil(t[-1] / T - 1e-9))):
        m = (t > k * T + 1e-9) & (t <= (k + 1) * T + 1e-9)
        if m.any():
            rows.append({"period": k + 1, "max_pct": 100 * float(err[m].max()),
                         "rms_pct": 100 * float(np.sqrt(np.mean(err[m] ** 2)))})
    return rows


def one(a, cfl):
    s = scene(cfl, a.periods, not a.no_sponge, a.length)
    path = os.path.join(a.work, "cfl%g.json" % cfl)
    with open(path, "w") as f:
        json.dump(s, f)
    h5 = path[:-5] + ".h5"
    r = pc.run(a.exe, path, h5, 1)
    T = s["domain"]["left"]["velocity"]["period"]
    r.update(cfl=cfl, length_m=s["domain"]["length"],
             cycles=pc.cycle_difference(pc.tip_track(h5), T),
             flow_rate=flow_rate_error(h5, T, s["domain"]["left"]["velocity"]["amplitude"],
                                       s["domain"]["height"]))
    with h5py.File(h5, "r") as f:
        snaps = f["snapshots"]
        last = sorted(snaps)[int(snaps.attrs["frames_complete"]) - 1]
        r["exchange_density_peak_pct"] = 100 * float(
            snaps[last].attrs.get("exchange_density_peak", float("nan")))
        if "diagnosis" in f:
            d = json.loads(f["diagnosis"].attrs["json"])
            r["stopped_at"] = d["particles"][0]["position"] if d.get("particles") else None
            r["stopped_because"] = d["reason"]
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", default=os.path.join(pc.ROOT, "build", "solver", "mitralsph"))
    ap.add_argument("--periods", type=int, default=3)
    ap.add_argument("--cfl", type=float, nargs="+", default=[0.18, 0.19, 0.2, 0.21, 0.22])
    ap.add_argument("--no-sponge", action="store_true")
    ap.add_argument("--length", type=float, default=None, help="domain.length (m)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", default=tempfile.mkdtemp(prefix="mitralsph_periods_"))
    ap.add_argument("--out", default=os.path.join(HERE, "results", "open_sides_periods.json"))
    a = ap.parse_args()
    if not os.path.exists(a.exe):
        sys.exit("needs %s (build first, or --exe)" % a.exe)
    os.makedirs(a.work, exist_ok=True)
    with ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda c: one(a, c), a.cfl))
    print("sponge: %s; %d periods; channel %g m; %s" % (
        "off" if a.no_sponge else "on", a.periods, rows[0]["length_m"], pc.machine_line()))
    print("| CFL | t reached (s) | stopped at (mm) | tip swing per period (mm) | "
          "flow rate off the inflow per period: max / rms (% of peak) | "
          "exchange layer's density, peak (%) |")
    print("|---:|---:|---|---|---|---:|")
    for r in rows:
        at = r.get("stopped_at")
        print("| %g | %.3f | %s | %s | %s | %.1f |" % (
            r["cfl"], r["t_end"],
            "(%.1f, %.1f), %s" % (1e3 * at[0], 1e3 * at[1], r["stopped_because"])
            if at else "—",
            "; ".join("+%.2f / -%.2f" % (c["tip_downstream_mm"], c["tip_upstream_mm"])
                      for c in r["cycles"]),
            "; ".join("%.2f / %.2f" % (q["max_pct"], q["rms_pct"]) for q in r["flow_rate"]),
            r["exchange_density_peak_pct"]))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump({"periods": a.periods, "sponge": not a.no_sponge, "length": a.length,
                   "runs": rows}, f, indent=1)


if __name__ == "__main__":
    main()
