#!/usr/bin/python3
"""Poiseuille start-up convergence study (Morris, Fox & Zhu 1997).

Runs `mitralsph run` on the plane Poiseuille case (gap 1e-3 m, nu = 1e-6 m^2/s, F = 2e-4 m/s^2,
periodic channel of length 10 dx) at several resolutions, measures the L2 error of the fluid
particles' u(y) at t = 0.1125 s against the analytic series, divided by the steady centre-line
velocity F L^2 / (8 nu), and reports the observed order of convergence (log-log slope).

A benchmark, not a test: it prints a table, writes results/poiseuille_convergence.json and
results/poiseuille_convergence.png, and never fails on a number. See tests/bench/README.md.
"""
import argparse
import json
import math
import os
import platform
import re
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

L, NU, RHO, F = 1e-3, 1e-6, 1000.0, 2e-4
T_END = 0.1125
U_MAX = F * L * L / (8 * NU)
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def poiseuille(y, t, terms=200):
    """Analytic start-up profile (validation.md, Morris et al. 1997)."""
    u = F / (2 * NU) * y * (L - y)
    for n in range(terms):
        k = 2 * n + 1
        u -= (4 * F * L * L / (NU * math.pi**3 * k**3) * np.sin(k * math.pi * y / L)
              * math.exp(-k * k * math.pi**2 * NU * t / (L * L)))
    return u


def scene(across):
    dx = L / across
    return {
        "fluid": {"density": RHO, "viscosity": NU * RHO},
        "body_force": {"amplitude": [F, 0.0], "waveform": "constant"},
        "domain": {
            "length": 10 * dx, "height": L,
            "left": {"type": "periodic"}, "right": {"type": "periodic"},
            "bottom": {"type": "wall", "velocity": 0.0}, "top": {"type": "wall", "velocity": 0.0},
        },
        "bodies": [],
        "resolution": {"dx": dx},
        "time": {"end": T_END, "output_interval": T_END},
    }


def last_frame(path):
    with h5py.File(path, "r") as f:
        kinds = json.loads(f.attrs["kinds"])
        snaps = f["snapshots"]
        n = int(snaps.attrs["frames_complete"])
        g = snaps["%06d" % (n - 1)]
        kind = g["kind"][()]
        fluid = kind == kinds["fluid"]
        return (float(g.attrs["time"]), int(g.attrs["step"]), g["position"][()][fluid],
                g["velocity"][()][fluid])


def run_case(exe, across, threads, workdir):
    scene_path = os.path.join(workdir, "poiseuille_%d.json" % across)
    out_path = os.path.join(workdir, "poiseuille_%d.h5" % across)
    with open(scene_path, "w") as f:
        json.dump(scene(across), f)
    t0 = time.perf_counter()
    proc = subprocess.run([exe, "run", scene_path, "-o", out_path, "--threads", str(threads)],
                          capture_output=True, text=True)
    wall_total = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit("mitralsph run failed at %d across (exit %d):\n%s" %
                 (across, proc.returncode, proc.stderr[-4000:]))
    m = re.search(r"(\d+) particles, (\d+) steps, t = \S+ s, ([\d.]+) s wall, ([\d.e+-]+) "
                  r"particle-steps/s", proc.stdout)
    if not m:
        sys.exit("could not read the run summary from: " + proc.stdout)
    t, step, x, v = last_frame(out_path)
    err = math.sqrt(np.mean((v[:, 0] - poiseuille(x[:, 1], t)) ** 2)) / U_MAX
    centre = np.abs(x[:, 1] - L / 2) < 0.75 * L / across
    return {
        "across": across, "dx": L / across, "particles": int(m.group(1)),
        "fluid_particles": int(len(x)), "steps": int(m.group(2)),
        "wall_s": float(m.group(3)), "wall_total_s": wall_total,
        "particle_steps_per_s": float(m.group(4)), "time": t,
        "l2_error": err, "centre_u_over_umax": float(np.mean(v[centre, 0]) / U_MAX),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "solver", "mitralsph"))
    ap.add_argument("--across", type=int, nargs="+", default=[10, 20, 40, 80])
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    args = ap.parse_args()
    if not os.access(args.exe, os.X_OK):
        sys.exit("no solver at %s: build it first (cmake --build build) or pass --exe" % args.exe)
    os.makedirs(args.out, exist_ok=True)

    rows = []
    with tempfile.TemporaryDirectory(prefix="mitralsph_bench_") as work:
        for n in args.across:
            rows.append(run_case(args.exe, n, args.threads, work))
            r = rows[-1]
            print("ran %3d across: error %.4f%%, %.1f s" % (n, 100 * r["l2_error"], r["wall_s"]),
                  file=sys.stderr)

    print("Poiseuille start-up, t = %.4f s, L2 error / u_max (u_max = %.3g m/s), %d thread(s)" %
          (T_END, U_MAX, args.threads))
    print("%9s %10s %7s %9s %18s %12s %11s" %
          ("N across", "particles", "steps", "wall (s)", "particle-steps/s", "L2 error", "u_c/u_max"))
    for r in rows:
        print("%9d %10d %7d %9.2f %18.3g %11.4f%% %11.4f" %
              (r["across"], r["particles"], r["steps"], r["wall_s"], r["particle_steps_per_s"],
               100 * r["l2_error"], r["centre_u_over_umax"]))
    order = None
    if len(rows) >= 2:
        lx = np.log([r["dx"] for r in rows])
        ly = np.log([r["l2_error"] for r in rows])
        order = float(np.polyfit(lx, ly, 1)[0])
        pairwise = [float((ly[i] - ly[i + 1]) / (lx[i] - lx[i + 1])) for i in range(len(rows) - 1)]
        print("observed order (log-log slope, least squares): %.2f; between neighbours: %s" %
              (order, ", ".join("%.2f" % p for p in pairwise)))
        for r, p in zip(rows[1:], pairwise):
            r["order_from_previous"] = p

    result = {
        "case": "poiseuille_startup", "time": T_END, "u_max": U_MAX,
        "reference": "Morris, Fox & Zhu, J. Comput. Phys. 136 (1997); validation.md",
        "threads": args.threads, "machine": platform.node(), "cpu_count": os.cpu_count(),
        "date": time.strftime("%Y-%m-%d %H:%M:%S"), "observed_order": order, "runs": rows,
    }
    json_path = os.path.join(args.out, "poiseuille_convergence.json")
    with open(json_path, "w") as f:
        json.dump(result, f, indent=2)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ns = np.array([r["across"] for r in rows], dtype=float)
    errs = np.array([r["l2_error"] for r in rows])
    ax1.loglog(ns, 100 * errs, "o-", label="ISPH")
    for p, style in ((1, ":"), (2, "--")):
        ax1.loglog(ns, 100 * errs[0] * (ns[0] / ns) ** p, "k" + style, lw=0.8,
                   label="order %d" % p)
    ax1.set_xticks(ns, ["%d" % n for n in ns])
    ax1.minorticks_off()
    ax1.set_xlabel("particles across the gap (dx = 1e-3 m / N)")
    ax1.set_ylabel("L2 error / u_max (%)")
    ax1.set_title("Poiseuille start-up, t = %.4f s%s" %
                  (T_END, "" if order is None else ", observed order %.2f" % order))
    ax1.legend()
    ax1.grid(True, alpha=0.3)
    ax2.semilogx([r["particles"] for r in rows], [r["particle_steps_per_s"] for r in rows], "s-")
    ax2.set_ylim(bottom=0)
    ax2.set_xlabel("particles (fluid and wall)")
    ax2.set_ylabel("particle-steps / s")
    ax2.set_title("throughput, %d thread%s" % (args.threads, "" if args.threads == 1 else "s"))
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    png_path = os.path.join(args.out, "poiseuille_convergence.png")
    fig.savefig(png_path, dpi=120)
    print("wrote %s and %s" % (os.path.relpath(json_path, ROOT), os.path.relpath(png_path, ROOT)))


if __name__ == "__main__":
    main()
