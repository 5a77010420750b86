#!/usr/bin/env /usr/bin/python3
"""Solid sub-cycling against none: the same leaflet scene with method.solid_substeps "auto"
(one projection per fluid step, the solid sub-stepped inside it) and "off" (one projection per
solid step), wall time and tip trajectory side by side.

  /usr/bin/python3 tests/bench/solid_substeps.py [--build build] [--end 0.02] [--out DIR]

Prints the speed-up and the largest tip-trajectory difference relative to the tip's largest
displacement (issue 3 asks for 1%). The scene is the paper's at the leaflet test's resolution
(fluid 1 mm, leaflet 0.25 mm); "off" takes a projection every 2.4e-6 s, so keep --end short.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paper_case import tip_track  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--end", type=float, default=0.02)
    ap.add_argument("--out", default=tempfile.mkdtemp(prefix="mitralsph_substeps_"))
    a = ap.parse_args()
    exe = os.path.join(a.build, "solver", "mitralsph")
    if not os.path.exists(exe):
        sys.exit("needs %s (build first)" % exe)
    with open(os.path.join(os.path.dirname(__file__), "../../api/examples/default.json")) as f:
        bodies = json.load(f)["bodies"]
    bodies[0]["dx"] = 2.5e-4
    tracks, walls = {}, {}
    for mode in ("auto", "off"):
        scene = {"resolution": {"dx": 1e-3}, "bodies": bodies,
                 "time": {"end": a.end, "output_interval": a.end / 4},
                 "method": {"solid_substeps": mode}}
        sp = os.path.join(a.out, mode + ".json")
        with open(sp, "w") as f:
            json.dump(scene, f)
        res = os.path.join(a.out, mode + ".h5")
        t0 = time.time()
        subprocess.run([exe, "run", sp, "-o", res, "--threads", "1"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        walls[mode] = time.time() - t0
        tracks[mode] = tip_track(res)
        print("%-4s wall %8.1f s" % (mode, walls[mode]), flush=True)
    A, B = tracks["auto"], tracks["off"]
    disp = np.hypot(B[:, 1] - B[0, 1], B[:, 2] - B[0, 2]).max()
    diff = np.hypot(A[:, 1] - B[:, 1], A[:, 2] - B[:, 2]).max()
    print("speed-up %.1fx; tip displacement up to %.4g m; largest auto-off difference %.3g m "
          "(%.2f%% of it)" % (walls["off"] / walls["auto"], disp, diff, 100 * diff / disp))


if __name__ == "__main__":
    main()
