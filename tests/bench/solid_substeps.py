#!/usr/bin/env /usr/bin/python3
"""Solid sub-cycling against none (issue 3, item 3): the same leaflet scene with
method.solid_substeps "auto" (the solid sub-stepped inside each fluid step) and "off" (every
step a solid step), for each scheme, wall time and tip trajectory side by side.

  /usr/bin/python3 tests/bench/solid_substeps.py [--build build] [--end 0.06]
      [--schemes wcsph isph] [--sound-speed 20] [--cfl-ladder 0.2 0.05 0.02 [--against-off]]
      [--shear-modulus G] [--out DIR]

Prints, per scheme, the speed-up and the largest tip-trajectory difference relative to the
tip's largest displacement (issue 3 asks for 1%), or where a run stopped and why, and each
run's largest bending wave (the leaflet's x displacement off a smooth fit along it, rms); writes
DIR/solid_substeps.json. The scene is the paper's at the leaflet test's resolution (fluid 1 mm,
leaflet 0.25 mm); "off" takes a step every ~2.5e-6 s (WCSPH at c0 = 20 m/s: 80-95 s to
t = 0.06 s on one core). ISPH's "off" stops after ~7,760 steps (t = 18.7 ms): a bending wave
along the leaflet at the fluid kernel's scale (the README's "Why small steps failed"); before
the Shepard-mean reference beside bodies it stopped at step ~2,990 (t = 7.2 ms, a mode in the
fluid's first column behind the leaflet), before the elastic rows' own continuity at step ~275
(tests/bench/README.md).

--cfl-ladder (ISPH, "auto"): the same scene at each CFL number, fewer solid sub-steps per
fluid step as the fluid step shrinks, and each run's largest tip-trajectory difference from
the smallest CFL's: how much the answer depends on the sub-cycling's ratio where "off" itself
cannot run (with the fluid's own time error in it too). With --against-off each rung is set
against ISPH's "off" instead (where "off" runs: a softer leaflet, --shear-modulus 12000, to
0.06 s), which shows whether the sub-cycled answer goes to the un-sub-cycled one as the fluid
step shrinks to the solid's.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paper_case import elastic_frames, tip_track  # noqa: E402

SUMMARY = re.compile(r"(\d+) particles, (\d+) steps, t = ([0-9.eE+-]+) s")
SUBSTEPS = re.compile(r"(\d+) solid sub-steps")
REASON = re.compile(r'"message": "([^"]*)"')


def track_difference(track, ref):
    """(largest distance between the two tip trajectories, the reference's largest
    displacement), both in m; tracks are (t, x, y) rows at the same outputs."""
    A, B = np.array(track), np.array(ref)
    disp = np.hypot(B[:, 1] - B[0, 1], B[:, 2] - B[0, 2]).max()
    return np.hypot(A[:, 1] - B[:, 1], A[:, 2] - B[:, 2]).max(), disp


def bending_wave(path):
    """The leaflet's short bending wave (the third mode, tests/bench/README.md): per output,
    the elastic particles' x displacement from t = 0 off a degree-5 polynomial fit along the
    leaflet (y), rms over them. Returns (largest rms in m, its time), or None without outputs."""
    start, worst = None, None
    for t, ids, x in elastic_frames(path):
        if start is None:
            start = dict(zip(ids, x))
        x0 = np.array([start[j] for j in ids])
        dx, y0 = x[:, 0] - x0[:, 0], x0[:, 1]
        rms = float(np.sqrt(((dx - np.polyval(np.polyfit(y0, dx, 5), y0)) ** 2).mean()))
        if worst is None or rms > worst[0]:
            worst = (rms, float(t))
    return worst


def run(exe, bodies, scheme, c0, mode, end, out, cfl=None):
    method = {"scheme": scheme, "solid_substeps": mode}
    if scheme == "wcsph":
        method["sound_speed"] = c0
    scene = {"resolution": {"dx": 1e-3}, "bodies": bodies, "method": method,
             "time": {"end": end, "output_interval": end / 60}}
    if cfl is not None:
        scene["time"]["cfl"] = cfl
    stem = os.path.join(out, "%s_%s" % (scheme, mode) + ("_cfl%g" % cfl if cfl else ""))
    with open(stem + ".json", "w") as f:
        json.dump(scene, f)
    t0 = time.time()
    p = subprocess.run([exe, "run", stem + ".json", "-o", stem + ".h5", "--threads", "1"],
                       capture_output=True, text=True)
    wall = time.time() - t0
    text = p.stdout + p.stderr
    m, why, sub = SUMMARY.search(text), REASON.search(text), SUBSTEPS.search(text)
    return {"scheme": scheme, "mode": mode, "sound_speed": c0 if scheme == "wcsph" else None,
            "cfl": cfl, "solid_substeps": int(sub.group(1)) if sub else None,
            "finished": p.returncode == 0, "wall_s": wall,
            "steps": int(m.group(2)) if m else None,
            "t_reached": float(m.group(3)) if m else None,
            "diagnosis": why.group(1) if why else None,
            "track": tip_track(stem + ".h5").tolist() if p.returncode == 0 else None,
            "bending_wave": bending_wave(stem + ".h5") if os.path.exists(stem + ".h5") else None}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--end", type=float, default=0.06)
    ap.add_argument("--schemes", nargs="+", default=["wcsph", "isph"])
    ap.add_argument("--sound-speed", type=float, default=20.0)
    ap.add_argument("--shear-modulus", type=float, default=None,
                    help="the leaflet's G in Pa (default: the scene's, Table I's 1.2 MPa)")
    ap.add_argument("--cfl-ladder", type=float, nargs="*", default=[],
                    help="ISPH auto at these CFL numbers instead of auto against off")
    ap.add_argument("--against-off", action="store_true",
                    help="with --cfl-ladder: also run ISPH \"off\" and set each rung against it")
    ap.add_argument("--out", default=tempfile.mkdtemp(prefix="mitralsph_substeps_"))
    a = ap.parse_args()
    exe = os.path.join(a.build, "solver", "mitralsph")
    if not os.path.exists(exe):
        sys.exit("needs %s (build first)" % exe)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(os.path.dirname(__file__), "../../api/examples/default.json")) as f:
        bodies = json.load(f)["bodies"]
    bodies[0]["dx"] = 2.5e-4
    if a.shear_modulus is not None:
        bodies[0]["material"]["shear_modulus"] = a.shear_modulus
    if a.cfl_ladder:
        return cfl_ladder(exe, bodies, sorted(a.cfl_ladder, reverse=True), a.end, a.out,
                          a.against_off)
    rows = []
    print("| scheme | auto: wall (s) | off: wall (s) | speed-up | tip trajectory, largest "
          "auto-off difference / largest displacement | bending wave, auto / off |")
    print("|---|---:|---:|---:|---|---|")
    for scheme in a.schemes:
        r = {m: run(exe, bodies, scheme, a.sound_speed, m, a.end, a.out) for m in ("auto", "off")}
        rows += [r["auto"], r["off"]]
        name = scheme + (" (c0 = %g m/s)" % a.sound_speed if scheme == "wcsph" else "")
        if r["auto"]["finished"] and r["off"]["finished"]:
            diff, disp = track_difference(r["auto"]["track"], r["off"]["track"])
            print("| %s | %.1f | %.1f | %.1fx | %.3f%% (%.3g of %.3g mm) | %s |" % (
                name, r["auto"]["wall_s"], r["off"]["wall_s"],
                r["off"]["wall_s"] / r["auto"]["wall_s"], 100 * diff / disp, 1e3 * diff,
                1e3 * disp, waves(r)), flush=True)
        else:
            stopped = [m + " stopped at t = %s s (step %s): %s" % (
                r[m]["t_reached"], r[m]["steps"], r[m]["diagnosis"])
                for m in ("auto", "off") if not r[m]["finished"]]
            print("| %s | %.1f | %.1f | — | %s | %s |" % (
                name, r["auto"]["wall_s"], r["off"]["wall_s"], "; ".join(stopped), waves(r)),
                flush=True)
    with open(os.path.join(a.out, "solid_substeps.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print("results: %s" % os.path.join(a.out, "solid_substeps.json"))


def wave_text(row):
    """The largest bending wave of a run as text: rms in um and when."""
    w = row["bending_wave"]
    return "—" if w is None else "%.2g um (t = %.4g s)" % (1e6 * w[0], w[1])


def waves(r):
    return " / ".join(wave_text(r[m]) for m in ("auto", "off"))


def cfl_ladder(exe, bodies, cfls, end, out, against_off=False):
    rows = [run(exe, bodies, "isph", 0, "auto", end, out, cfl) for cfl in cfls]
    ref = rows[-1]
    name = "CFL %g's" % cfls[-1]
    if against_off:
        ref = run(exe, bodies, "isph", 0, "off", end, out)
        name = '"off"\'s (%s fluid steps, %.1f s)' % (ref["steps"], ref["wall_s"])
        rows.append(ref)
    print("| CFL | fluid steps | solid sub-steps per fluid step | wall (s) | tip trajectory, "
          "largest difference from %s / its largest displacement | bending wave |" % name)
    print("|---:|---:|---:|---:|---|---|")
    for r in rows:
        if not r["finished"] or not ref["finished"]:
            what = "stopped at t = %s s (step %s): %s" % (r["t_reached"], r["steps"],
                                                         r["diagnosis"])
        elif r is ref and against_off:
            what = "—"
        else:
            diff, disp = track_difference(r["track"], ref["track"])
            r["difference"] = float(diff / disp)
            what = "%.2f%% (%.3g of %.3g mm)" % (100 * diff / disp, 1e3 * diff, 1e3 * disp)
        per = r["solid_substeps"] / r["steps"] if r["steps"] and r["solid_substeps"] else 0
        cfl = "off" if r["cfl"] is None else "%g" % r["cfl"]
        print("| %s | %s | %.0f | %.1f | %s | %s |" % (cfl, r["steps"], per, r["wall_s"], what,
                                                   wave_text(r)), flush=True)
    with open(os.path.join(out, "solid_substeps_cfl.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print("results: %s" % os.path.join(out, "solid_substeps_cfl.json"))


if __name__ == "__main__":
    main()
