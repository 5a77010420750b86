#!/usr/bin/python3
"""Speed against accuracy (issue 6): ISPH beside WCSPH, PySPH as a peer, throughput and memory.

One command regenerates every number, both charts and the peer table of the README's "Speed and
accuracy" section:

    /usr/bin/python3 tests/bench/speed_accuracy.py            # ~30-40 min on 2 cores
    /usr/bin/python3 tests/bench/speed_accuracy.py --quick    # smaller ladders, ~5 min

It needs the release build (`build/solver/mitralsph`, `build/tests/mitralsph_step_profile`,
or --exe / --profile-exe), Debian's python3-numpy, python3-h5py, python3-matplotlib, and for
the peer table Debian's python3-pysph (plus a C++ compiler, which PySPH uses to build each
example on first use). It installs nothing: without PySPH it says so and leaves the peer table
out (--no-pysph skips it on purpose).

What it runs (timed runs are pinned with taskset to one core, or two for the 2-thread runs):
  1. accuracy ladders through `mitralsph run` (1 thread), each scheme at each resolution:
     Poiseuille start-up (L2 error / u_max at t = 0.1125 s, Morris et al. 1997), Womersley
     (worst L2 error / amplitude over 8 phases of the second period), Taylor-Green at Re = 100
     (decay-rate error of the fitted mode amplitude, and the L1 error of |u| at t = 1 s as
     PySPH's example defines it);
  2. throughput through `mitralsph_step_profile` on the Taylor-Green box (no walls) from 2,500
     to 40,000 particles, 1 and 2 threads: particle-steps/s, ISPH pressure iterations per solve,
     bytes per particle (data structures, and peak resident memory); and the throughput
     target's case, the Poiseuille start-up in a 40 x 400 periodic channel (18,400 particles)
     through `mitralsph run`, 1 and 2 threads, with its error (long_channel.md);
  3. peers: PySPH's taylor_green example with --scheme edac at the same particle count and end
     time, one core, against our WCSPH and ISPH.
Results: tests/bench/results/speed_accuracy.{json,csv}, tests/bench/results/peer_table.md, and
the charts docs/img/error_vs_wall_time.png and docs/img/throughput.png.
A benchmark, not a test: it never fails on a number.
"""
import argparse
import cmath
import csv
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# Plane Poiseuille and Womersley channels (validation.md; tests/validation/*).
L, NU, RHO = 1e-3, 1e-6, 1000.0
F_POIS, T_POIS = 2e-4, 0.1125
U_POIS = F_POIS * L * L / (8 * NU)
F0_WOM, T_WOM = 2e-3, 0.1
# Taylor-Green at Re = U L / nu = 100 on the unit box.
TG_U, TG_NU, TG_END = 1.0, 0.01, 1.0

# The schemes and options the ladders and throughput runs compare: ISPH with its default
# pressure solver (multigrid-preconditioned BiCGSTAB), ISPH with the incomplete LU it had
# before, and WCSPH.
METHODS = {"isph": {"scheme": "isph"},
           "isph-ilu": {"scheme": "isph", "pressure_solver": "ilu"},
           "wcsph": {"scheme": "wcsph"}}


def poiseuille(y, t, terms=200, gap=L, nu=NU, force=F_POIS):
    """Start-up of plane Poiseuille flow between walls at y = 0 and y = gap (Morris et al. 1997)."""
    u = force / (2 * nu) * y * (gap - y)
    for n in range(terms):
        k = 2 * n + 1
        u = u - (4 * force * gap * gap / (nu * math.pi ** 3 * k ** 3) * np.sin(k * math.pi * y / gap)
                 * math.exp(-k * k * math.pi ** 2 * nu * t / (gap * gap)))
    return u


def womersley(y, t, terms=2000):
    """Start-up series of tests/validation/analytic.hpp (f = f0 sin(w t) from rest)."""
    w = 2 * math.pi / T_WOM
    a = L / 2
    Y = y - a
    s, c = math.sin(w * t), math.cos(w * t)
    u = np.zeros_like(y)
    for m in range(terms):
        k = (2 * m + 1) * math.pi / (2 * a)
        sig = NU * k * k
        beta = (4 if m % 2 == 0 else -4) / ((2 * m + 1) * math.pi)
        u += (beta * F0_WOM * (sig * s - w * c + w * math.exp(-sig * t)) / (sig * sig + w * w)
              * np.cos(k * Y))
    return u


def womersley_amplitude():
    w = 2 * math.pi / T_WOM
    lam = (1 + 1j) * math.sqrt(w / (2 * NU))
    a = L / 2
    return max(abs(F0_WOM / w * (1 - cmath.cosh(lam * (y - a)) / cmath.cosh(lam * a)))
               for y in np.linspace(0, L, 1001))


def channel_scene(across, force, end, interval, scheme, length_dx=10, gap=L, nu=NU, rho=RHO):
    dx = gap / across
    return {
        "fluid": {"density": rho, "viscosity": nu * rho},
        "body_force": force,
        "domain": {"length": length_dx * dx, "height": gap,
                   "left": {"type": "periodic"}, "right": {"type": "periodic"},
                   "bottom": {"type": "wall", "velocity": 0.0},
                   "top": {"type": "wall", "velocity": 0.0}},
        "bodies": [], "resolution": {"dx": dx},
        "time": {"end": end, "output_interval": interval},
        "method": dict(METHODS[scheme]),
    }


def tg_scene(n, scheme, end=TG_END, interval=0.1):
    periodic = {"type": "periodic"}
    return {
        "fluid": {"density": RHO, "viscosity": TG_NU * RHO,
                  "initial_velocity": {"type": "taylor_green", "amplitude": TG_U}},
        "domain": {"length": 1.0, "height": 1.0, "left": periodic, "right": periodic,
                   "bottom": periodic, "top": periodic},
        "bodies": [], "resolution": {"dx": 1.0 / n},
        "time": {"end": end, "output_interval": interval},
        "method": dict(METHODS[scheme]),
    }


def frames(path):
    with h5py.File(path, "r") as f:
        kinds = json.loads(f.attrs["kinds"])
        snaps = f["snapshots"]
        for k in range(int(snaps.attrs["frames_complete"])):
            g = snaps["%06d" % k]
            fluid = g["kind"][()] == kinds["fluid"]
            yield float(g.attrs["time"]), g["position"][()][fluid], g["velocity"][()][fluid]


def timed(cmd, cpus, allow_fail=False):
    """Runs cmd pinned to `cpus`; returns (stdout, wall seconds, peak RSS bytes of the child),
    or (None, wall, stderr) when it fails and allow_fail is set."""
    if shutil.which("taskset") and cpus:
        cmd = ["taskset", "-c", cpus] + cmd
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = proc.communicate()
    wall = time.perf_counter() - t0
    # ru_maxrss of all waited-for children so far is a maximum; each run gets its own wait4.
    rss = 0
    try:
        import resource
        rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024
    except Exception:
        pass
    if proc.returncode != 0 and allow_fail:
        return None, wall, err
    if proc.returncode != 0:
        sys.exit("failed (exit %d): %s\n%s" % (proc.returncode, " ".join(cmd), err[-3000:]))
    return out, wall, rss


def run_solver(exe, scene, work, name, cpu, threads=1):
    scene_path = os.path.join(work, name + ".json")
    out_path = os.path.join(work, name + ".h5")
    with open(scene_path, "w") as f:
        json.dump(scene, f)
    out, wall, err = timed([exe, "run", scene_path, "-o", out_path, "--threads", str(threads)],
                           cpu, allow_fail=True)
    if out is None:
        m = re.search(r'"message": "([^"]*)"', err)
        return None, {"failed": m.group(1) if m else err[-300:]}
    m = re.search(r"(\d+) particles, (\d+) steps, t = \S+ s, ([\d.]+) s wall, ([\d.e+-]+) "
                  r"particle-steps/s", out)
    if not m:
        sys.exit("could not read the run summary of %s from: %s" % (name, out))
    return out_path, {"particles": int(m.group(1)), "steps": int(m.group(2)),
                      "wall_s": float(m.group(3)), "particle_steps_per_s": float(m.group(4))}


def tg_errors(fr):
    """Decay rate of the projected mode amplitude (least squares on log A) and its error; the
    L1 error of |u| at the last frame normalised by the mean exact |u| (PySPH's definition);
    and the decay rate of max |u| (PySPH's 'decay' output), for the peer table."""
    k = 2 * math.pi
    exact = 2 * k * k * TG_NU
    ts, amps, vmax = [], [], []
    l1 = None
    for t, x, v in fr:
        mu = -np.cos(k * x[:, 0]) * np.sin(k * x[:, 1])
        mv = np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])
        amps.append(float(np.sum(v[:, 0] * mu + v[:, 1] * mv) / np.sum(mu * mu + mv * mv)))
        ts.append(t)
        vmag = np.hypot(v[:, 0], v[:, 1])
        vmax.append(float(vmag.max()))
        ve = TG_U * math.exp(-exact * t) * np.hypot(mu, mv)
        l1 = float(np.mean(np.abs(vmag - ve)) / np.mean(ve))
    rate = -np.polyfit(ts, np.log(amps), 1)[0]
    rate_max = -np.polyfit(ts, np.log(vmax), 1)[0]
    return {"decay_rate": float(rate), "decay_rate_error": float((rate - exact) / exact),
            "decay_rate_max_u": float(rate_max),
            "decay_rate_max_u_error": float((rate_max - exact) / exact), "l1_error": l1,
            # The chart's error: the L1 error of |u| falls with resolution; the decay rate's
            # error changes sign between resolutions (0.06% at 50^2, 0.59% at 100^2).
            "error": l1}


def accuracy_ladders(args, work, ladders=None, schemes=("isph", "isph-ilu", "wcsph")):
    rows = []
    ladders = ladders or {
        "poiseuille": [10, 20, 40] if args.quick else [10, 20, 40, 80],
        "womersley": [10, 20] if args.quick else [10, 20, 40],
        "taylor_green": [25, 50] if args.quick else [25, 50, 100],
    }
    amp = womersley_amplitude()
    for case, ladder in ladders.items():
        for scheme in schemes:
            for n in ladder:
                name = "%s_%s_%d" % (case, scheme, n)
                if case == "poiseuille":
                    sc = channel_scene(n, {"amplitude": [F_POIS, 0.0], "waveform": "constant"},
                                       T_POIS, T_POIS, scheme)
                elif case == "womersley":
                    sc = channel_scene(n, {"amplitude": [F0_WOM, 0.0], "mean": [0.0, 0.0],
                                           "waveform": "sine", "period": T_WOM},
                                       2 * T_WOM, T_WOM / 8, scheme)
                else:
                    sc = tg_scene(n, scheme)
                path, r = run_solver(args.exe, sc, work, name, args.cpu)
                if path is None:
                    row = {"case": case, "scheme": scheme, "resolution": n, "threads": 1}
                    row.update(r)
                    rows.append(row)
                    print("%-12s %-8s %4d: FAILED: %s" % (case, scheme, n, r["failed"]),
                          file=sys.stderr)
                    continue
                fr = list(frames(path))
                if case == "poiseuille":
                    t, x, v = fr[-1]
                    err = {"error": math.sqrt(np.mean((v[:, 0] - poiseuille(x[:, 1], t)) ** 2))
                           / U_POIS}
                elif case == "womersley":
                    worst = 0
                    for t, x, v in fr:
                        if t <= T_WOM + 1e-9:
                            continue
                        worst = max(worst, math.sqrt(np.mean((v[:, 0] - womersley(x[:, 1], t))
                                                             ** 2)) / amp)
                    err = {"error": worst}
                else:
                    err = tg_errors(fr)
                os.remove(path)
                row = {"case": case, "scheme": scheme, "resolution": n, "threads": 1}
                row.update(r)
                row.update(err)
                rows.append(row)
                print("%-12s %-8s %4d: %7d particles %6d steps %8.2f s  %.3g p-steps/s  "
                      "error %.4f%%" % (case, scheme, n, r["particles"], r["steps"], r["wall_s"],
                                        r["particle_steps_per_s"], 100 * row["error"]),
                      file=sys.stderr)
    return rows


def throughput(args, work):
    rows = []
    sizes = [50, 100, 128] if args.quick else [50, 100, 128, 200]
    for scheme in ("wcsph", "isph", "isph-ilu"):
        for n in sizes:
            scene_path = os.path.join(work, "tg_profile_%s_%d.json" % (scheme, n))
            with open(scene_path, "w") as f:
                json.dump(tg_scene(n, scheme), f)
            # About 1e7 particle-steps for WCSPH, 2.5e6 for ISPH: a few seconds each.
            steps = max(20, int((1e7 if scheme == "wcsph" else 2.5e6) / (n * n)))
            if args.quick:
                steps = max(10, steps // 4)
            for threads in args.threads:
                cpus = args.cpu if threads == 1 else args.cpus2
                out, wall, _ = timed([args.profile_exe, scene_path, "--steps", str(steps),
                                      "--threads", str(threads)], cpus)
                r = json.loads(out.strip().splitlines()[-1])
                r["case"] = "taylor_green_box"
                r["scheme"] = scheme  # the option too ("isph-ilu"), not only the scheme
                r["resolution"] = n
                rows.append(r)
                print("profile %-8s %3d^2 %d thread(s): %.3g particle-steps/s, %.0f B/particle "
                      "(structures), %.0f B/particle (peak RSS), %.1f pressure iterations" %
                      (scheme, n, threads, r["particle_steps_per_s"],
                       r["bytes"]["per_particle_structures"], r["bytes"]["per_particle_peak_rss"],
                       r["pressure_iterations_mean"]), file=sys.stderr)
    return rows


def long_channel(args, work):
    """The throughput target's case (issue 6): the Poiseuille start-up in a periodic channel of
    40 particles across and 400 along (16,000 fluid particles, 18,400 with the walls), as
    DualSPHysics' 16,000-particle channel; full solver runs (output at the end only), 1 and 2
    threads, with the L2 error of the profile at t = 0.1125 s."""
    rows = []
    for scheme in ("wcsph", "isph"):
        for threads in args.threads:
            sc = channel_scene(40, {"amplitude": [F_POIS, 0.0], "waveform": "constant"},
                               T_POIS, T_POIS, scheme, length_dx=400)
            name = "poiseuille_long_%s_%d" % (scheme, threads)
            cpus = args.cpu if threads == 1 else args.cpus2
            path, r = run_solver(args.exe, sc, work, name, cpus, threads)
            row = {"case": "poiseuille_long", "scheme": scheme, "resolution": 40,
                   "threads": threads}
            row.update(r)
            if path is not None:
                t, x, v = list(frames(path))[-1]
                row["error"] = math.sqrt(np.mean((v[:, 0] - poiseuille(x[:, 1], t)) ** 2)) / U_POIS
                os.remove(path)
                print("poiseuille 40x400 %-5s %d thread(s): %d particles %d steps %.2f s  "
                      "%.3g p-steps/s (%.3g per core)  error %.4f%%" %
                      (scheme, threads, r["particles"], r["steps"], r["wall_s"],
                       r["particle_steps_per_s"], r["particle_steps_per_s"] / threads,
                       100 * row["error"]), file=sys.stderr)
            rows.append(row)
    return rows


def write_target_table(rows, machine, path):
    lines = ["Poiseuille start-up, periodic channel 40 x 400 particles (16,000 fluid, 18,400 with "
             "the walls), t = 0.1125 s, full solver runs (%s)." % machine, "",
             "| scheme | threads | particles | steps | wall (s) | particle-steps/s | per core "
             "| L2 error / u_max |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if "failed" in r:
            lines.append("| %s | %d | | | | failed: %s | | |" %
                         (r["scheme"].upper(), r["threads"], r["failed"]))
            continue
        lines.append("| %s | %d | %d | %d | %.2f | %.3g | %.3g | %.3f%% |" %
                     (r["scheme"].upper(), r["threads"], r["particles"], r["steps"], r["wall_s"],
                      r["particle_steps_per_s"], r["particle_steps_per_s"] / r["threads"],
                      100 * r["error"]))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


def pysph_available():
    try:
        subprocess.run(["/usr/bin/python3", "-c", "import pysph"], check=True,
                       capture_output=True)
        return True
    except subprocess.CalledProcessError:
        return False


def run_pysph_example(args, out_dir, example, options):
    """Runs pysph.examples.EXAMPLE on one core; returns the run time its log reports (or the
    wall time), the wall time, its last step (from the output files' names) and the
    results.npz its own post-processing writes."""
    cmd = ["/usr/bin/python3", "-m", "pysph.examples." + example] + options + ["-d", out_dir]
    _, wall, _ = timed(cmd, args.cpu)
    log = open(os.path.join(out_dir, example + ".log")).read()
    m = re.search(r"Run took: ([\d.]+) secs", log)
    run_s = float(m.group(1)) if m else wall
    files = [f for f in os.listdir(out_dir) if re.match(example + r"_\d+\.(hdf5|npz)$", f)]
    last_step = max(int(re.search(r"_(\d+)\.", f).group(1)) for f in files)
    return run_s, wall, last_step, np.load(os.path.join(out_dir, "results.npz"))


def run_pysph(args, work, nx, tf):
    """PySPH's taylor_green example, EDAC scheme, one core; its own post-processing writes
    results.npz (t, decay = max |u|, l1) that we read, and its log gives the run time."""
    run_s, wall, last_step, res = run_pysph_example(
        args, os.path.join(work, "pysph_tg_%d" % nx), "taylor_green",
        ["--scheme", "edac", "--nx", str(nx), "--tf", str(tf)])
    t, decay, l1 = res["t"], res["decay"], res["l1"]
    exact = 8 * math.pi ** 2 * TG_NU
    rate = -np.polyfit(t, np.log(decay), 1)[0]
    return {"code": "PySPH %s EDAC" % pysph_version(), "particles": nx * nx, "steps": last_step,
            "wall_s": run_s, "wall_total_s": wall, "particle_steps_per_s": nx * nx * last_step / run_s,
            "decay_rate_max_u_error": float((rate - exact) / exact), "l1_error": float(l1[-1])}


# PySPH's own Poiseuille example (pysph.examples.poiseuille, the transport-velocity scheme of
# Adami et al. 2013, its only scheme there): gap 1, length 0.4, dx = 1/60 (fixed in the
# example), nu = 0.01, rho = 1, Re = 0.0125 so u_max = 1.25e-4 and f = 1e-5. We run the same
# channel and compare both with the start-up series at the same time.
PP_GAP, PP_LEN, PP_DX, PP_NU, PP_UMAX = 1.0, 0.4, 1.0 / 60, 0.01, 1.25e-4
PP_F = PP_UMAX * 2 * PP_NU / (0.5 * PP_GAP) ** 2
PP_END = 10.0


def run_pysph_poiseuille(args, work):
    run_s, wall, last_step, res = run_pysph_example(
        args, os.path.join(work, "pysph_poiseuille"), "poiseuille", ["--tf", str(PP_END)])
    t = float(res["t"][-1])
    y, u = res["y"], res["u"]
    err = math.sqrt(np.mean((u - poiseuille(y, t, gap=PP_GAP, nu=PP_NU, force=PP_F)) ** 2))
    n_fluid = len(y)
    return {"code": "PySPH %s TVF" % pysph_version(), "particles": n_fluid, "steps": last_step,
            "time": t, "wall_s": run_s, "particle_steps_per_s": n_fluid * last_step / run_s,
            "error": err / PP_UMAX}


def our_poiseuille_peer(args, work, scheme):
    across = round(PP_GAP / PP_DX)
    sc = channel_scene(across, {"amplitude": [PP_F, 0.0], "waveform": "constant"}, PP_END,
                       PP_END, scheme, length_dx=round(PP_LEN / PP_DX), gap=PP_GAP, nu=PP_NU,
                       rho=1.0)
    path, r = run_solver(args.exe, sc, work, "peer_poiseuille_" + scheme, args.cpu)
    row = {"code": "MitralSPH " + scheme.upper()}
    if path is None:
        row.update(r)
        return row
    t, x, v = list(frames(path))[-1]
    err = math.sqrt(np.mean((v[:, 0] - poiseuille(x[:, 1], t, gap=PP_GAP, nu=PP_NU,
                                                    force=PP_F)) ** 2))
    os.remove(path)
    row.update(r)
    # particles: the fluid only, as PySPH's count (the summary counts walls too)
    row.update({"particles": len(x), "time": t, "error": err / PP_UMAX,
                "particle_steps_per_s": r["particle_steps_per_s"] * len(x) / r["particles"]})
    return row


def write_poiseuille_peer_table(rows, path):
    lines = ["Poiseuille start-up on PySPH's own example channel (gap 1, length 0.4, dx = 1/60, "
             "nu = 0.01, u_max = 1.25e-4), t = 0 to %g s, one core; error: L2 of u(y) against the "
             "start-up series at the end, / u_max; particles and particle-steps count the fluid "
             "only." % PP_END, "",
             "| code / scheme | fluid particles | steps | wall (s) | particle-steps/s per core "
             "| L2 error / u_max |", "|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        if "failed" in r:
            lines.append("| %s | | | | | failed: %s |" % (r["code"], r["failed"]))
            continue
        lines.append("| %s | %d | %d | %.2f | %.3g | %.3f%% |" %
                     (r["code"], r["particles"], r["steps"], r["wall_s"],
                      r["particle_steps_per_s"], 100 * r["error"]))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


def pysph_version():
    try:
        out = subprocess.run(["/usr/bin/python3", "-c", "import pysph; print(pysph.__version__)"],
                             capture_output=True, text=True).stdout.strip()
        return out
    except Exception:
        return "?"


def peers(args, work, ladder_rows):
    if args.no_pysph:
        return None, "peer table skipped (--no-pysph)"
    if not pysph_available():
        return None, ("PySPH not found: the peer table needs Debian's python3-pysph "
                      "(apt-get install python3-pysph), run with /usr/bin/python3")
    sizes = [50] if args.quick else [50, 100]
    # First use compiles the example's extension module: warm it up so the timing is the run.
    timed(["/usr/bin/python3", "-m", "pysph.examples.taylor_green", "--scheme", "edac", "--nx",
           "10", "--tf", "0.01", "-d", os.path.join(work, "pysph_warm")], args.cpu)
    table = []
    for nx in sizes:
        ps = run_pysph(args, work, nx, TG_END)
        ps["resolution"] = nx
        table.append(ps)
        for scheme in ("wcsph", "isph"):
            ours = [r for r in ladder_rows if r["case"] == "taylor_green" and r["scheme"] == scheme
                    and r["resolution"] == nx and "failed" not in r]
            if not ours:
                failed = [r for r in ladder_rows if r["case"] == "taylor_green"
                          and r["scheme"] == scheme and r["resolution"] == nx]
                if failed:
                    table.append({"code": "MitralSPH " + scheme.upper(), "resolution": nx,
                                  "failed": failed[0]["failed"]})
                continue
            r = ours[0]
            table.append({"code": "MitralSPH " + scheme.upper(), "resolution": nx,
                          "particles": r["particles"], "steps": r["steps"], "wall_s": r["wall_s"],
                          "particle_steps_per_s": r["particle_steps_per_s"],
                          "decay_rate_max_u_error": r["decay_rate_max_u_error"],
                          "l1_error": r["l1_error"]})
    return table, None


def poiseuille_peers(args, work):
    if args.no_pysph or not pysph_available():
        return []
    rows = [run_pysph_poiseuille(args, work)]
    for scheme in ("wcsph", "isph"):
        rows.append(our_poiseuille_peer(args, work, scheme))
    return rows


def write_peer_table(table, note, path):
    lines = ["Taylor-Green vortex, Re = 100, t = 0 to %.1f s, one core (taskset), same particle "
             "count; errors by PySPH's own definitions (decay rate of max |u|, L1 of |u| at the "
             "end)." % TG_END, ""]
    if table is None:
        lines.append(note)
    else:
        lines += ["| code / scheme | particles | steps | wall (s) | particle-steps/s per core "
                  "| decay-rate error | L1 error of |u| |",
                  "|---|---:|---:|---:|---:|---:|---:|"]
        for r in table:
            if "failed" in r:
                lines.append("| %s | %d | | | | failed: %s | |" %
                             (r["code"], r["resolution"] ** 2, r["failed"]))
                continue
            lines.append("| %s | %d | %d | %.2f | %.3g | %+.2f%% | %.2f%% |" %
                         (r["code"], r["particles"], r["steps"], r["wall_s"],
                          r["particle_steps_per_s"], 100 * r["decay_rate_max_u_error"],
                          100 * r["l1_error"]))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


LABELS = {"isph": "ISPH (multigrid)", "isph-ilu": "ISPH (incomplete LU)", "wcsph": "WCSPH"}


def charts(ladder, prof, img_dir, machine, channel=()):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(img_dir, exist_ok=True)
    cases = [("poiseuille", "Poiseuille start-up (L2 / u_max)"),
             ("womersley", "Womersley (worst-phase L2 / amplitude)"),
             ("taylor_green", "Taylor-Green Re 100 (L1 error of |u| at t = 1 s)")]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    for ax, (case, title) in zip(axes, cases):
        for scheme, style in (("isph", "o-"), ("isph-ilu", "^:"), ("wcsph", "s--")):
            rs = sorted((r for r in ladder if r["case"] == case and r["scheme"] == scheme
                         and "failed" not in r),
                        key=lambda r: r["resolution"])
            if not rs:
                continue
            ax.loglog([r["wall_s"] for r in rs], [100 * r["error"] for r in rs], style,
                      label=LABELS[scheme])
            for r in rs:
                ax.annotate(str(r["resolution"]), (r["wall_s"], 100 * r["error"]), fontsize=7,
                            textcoords="offset points", xytext=(3, 3))
        ax.set_xlabel("wall time, 1 thread (s)")
        ax.set_ylabel("error (%)")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle("Error against wall time (labels: particles across / per side). %s" % machine,
                 fontsize=9)
    fig.tight_layout()
    p1 = os.path.join(img_dir, "error_vs_wall_time.png")
    fig.savefig(p1, dpi=110)
    fig, ax = plt.subplots(figsize=(7, 4.4))
    for scheme in ("wcsph", "isph", "isph-ilu"):
        for threads, style in ((1, "o-"), (2, "s--")):
            rs = sorted((r for r in prof if r["scheme"] == scheme and r["threads"] == threads),
                        key=lambda r: r["particles"])
            if rs:
                ax.semilogx([r["particles"] for r in rs], [r["particle_steps_per_s"] / 1e6
                                                           for r in rs], style,
                            label="%s, %d thread%s" % (LABELS[scheme], threads,
                                                       "" if threads == 1 else "s"))
    for scheme, color in (("wcsph", "C0"), ("isph", "C2")):
        for threads, marker in ((1, "*"), (2, "P")):
            rs = [r for r in channel if r["scheme"] == scheme and r["threads"] == threads
                  and "failed" not in r]
            if rs:
                ax.plot([r["particles"] for r in rs], [r["particle_steps_per_s"] / 1e6 for r in rs],
                        marker, color=color, ms=11,
                        label="%s, %d thread%s, Poiseuille channel (full run)" %
                        (scheme.upper(), threads, "" if threads == 1 else "s"))
    ax.axhline(1.3, color="k", lw=0.8, ls=":", label="issue 6 target, WCSPH per core")
    ax.set_xlabel("particles (lines: Taylor-Green box, fully periodic, step only)")
    ax.set_ylabel("million particle-steps / s")
    ax.set_ylim(bottom=0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Throughput. %s" % machine, fontsize=9)
    fig.tight_layout()
    p2 = os.path.join(img_dir, "throughput.png")
    fig.savefig(p2, dpi=110)
    return p1, p2


def machine_line():
    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return "%s, %d cores, load %.1f at the start" % (cpu, os.cpu_count() or 0, load)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "solver", "mitralsph"))
    ap.add_argument("--profile-exe",
                    default=os.path.join(ROOT, "build", "tests", "mitralsph_step_profile"))
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--img", default=os.path.join(ROOT, "docs", "img"))
    ap.add_argument("--cpu", default="1", help="core for 1-thread runs (taskset -c)")
    ap.add_argument("--cpus2", default="0,1", help="cores for 2-thread runs")
    ap.add_argument("--quick", action="store_true", help="smaller ladders (a smoke run)")
    ap.add_argument("--no-pysph", action="store_true", help="leave the peer table out")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2],
                    help="thread counts of the throughput runs")
    ap.add_argument("--skip-ladders", action="store_true")
    ap.add_argument("--skip-throughput", action="store_true")
    ap.add_argument("--only-poiseuille-peers", action="store_true",
                    help="run only the Poiseuille peer table (PySPH's own channel)")
    ap.add_argument("--only-tg-peers", action="store_true",
                    help="run only the Taylor-Green peer table (our runs at PySPH's sizes)")
    args = ap.parse_args()
    for exe in (args.exe, args.profile_exe):
        if not os.access(exe, os.X_OK):
            sys.exit("no %s: build it first (cmake --build build) or pass --exe/--profile-exe" %
                     exe)
    os.makedirs(args.out, exist_ok=True)
    machine = machine_line()
    print("machine: " + machine, file=sys.stderr)
    if args.only_poiseuille_peers:
        with tempfile.TemporaryDirectory(prefix="mitralsph_speed_") as work:
            rows = poiseuille_peers(args, work)
        if not rows:
            sys.exit("PySPH not found: needs Debian's python3-pysph, run with /usr/bin/python3")
        write_poiseuille_peer_table(rows, os.path.join(args.out, "peer_poiseuille.md"))
        return
    if args.only_tg_peers:
        if not pysph_available():
            sys.exit("PySPH not found: needs Debian's python3-pysph, run with /usr/bin/python3")
        with tempfile.TemporaryDirectory(prefix="mitralsph_speed_") as work:
            sizes = [50] if args.quick else [50, 100]
            ladder = accuracy_ladders(args, work, {"taylor_green": sizes}, ("wcsph", "isph"))
            table, note = peers(args, work, ladder)
        write_peer_table(table, note, os.path.join(args.out, "peer_table.md"))
        return
    with tempfile.TemporaryDirectory(prefix="mitralsph_speed_") as work:
        ladder = [] if args.skip_ladders else accuracy_ladders(args, work)
        prof = [] if args.skip_throughput else throughput(args, work)
        channel = [] if args.skip_throughput else long_channel(args, work)
        table, note = peers(args, work, ladder) if ladder else (None, "no ladders run")
        pois_peers = poiseuille_peers(args, work)
    result = {"machine": machine, "host": platform.node(),
              "date": time.strftime("%Y-%m-%d %H:%M:%S"), "quick": args.quick,
              "ladders": ladder, "throughput": prof, "long_channel": channel, "peers": table,
              "peer_note": note, "poiseuille_peers": pois_peers}
    with open(os.path.join(args.out, "speed_accuracy.json"), "w") as f:
        json.dump(result, f, indent=2)
    keys = ["case", "scheme", "resolution", "threads", "particles", "steps", "wall_s",
            "particle_steps_per_s", "error"]
    with open(os.path.join(args.out, "speed_accuracy.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["bytes_per_particle_structures", "bytes_per_particle_peak_rss",
                           "pressure_iterations_mean"])
        for r in ladder + channel:
            w.writerow([r.get(k, "") for k in keys] + ["", "", ""])
        for r in prof:
            w.writerow([r.get(k, "") for k in keys] +
                       [r["bytes"]["per_particle_structures"], r["bytes"]["per_particle_peak_rss"],
                        r["pressure_iterations_mean"]])
    write_peer_table(table, note, os.path.join(args.out, "peer_table.md"))
    if pois_peers:
        write_poiseuille_peer_table(pois_peers, os.path.join(args.out, "peer_poiseuille.md"))
    if channel:
        write_target_table(channel, machine, os.path.join(args.out, "long_channel.md"))
    if ladder or prof:
        p1, p2 = charts(ladder, prof, args.img, machine, channel)
        print("wrote %s, %s" % (os.path.relpath(p1, ROOT), os.path.relpath(p2, ROOT)))
    print("wrote tests/bench/results/speed_accuracy.{json,csv}, peer_table.md, long_channel.md")


if __name__ == "__main__":
    main()
