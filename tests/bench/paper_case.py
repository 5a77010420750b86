#!/usr/bin/env /usr/bin/python3
"""The paper's case (the default scene): a full period, and the self-convergence of the tip.

  /usr/bin/python3 tests/bench/paper_case.py [--exe build/solver/mitralsph] [--threads 1]
  /usr/bin/python3 tests/bench/paper_case.py --convergence      # tip at T/4, three resolutions
  /usr/bin/python3 tests/bench/paper_case.py --scene api/examples/paper-geometry.json
  /usr/bin/python3 tests/bench/paper_case.py --periods 2        # periodicity, N x the steps

Period: runs `mitralsph run` on the scene (default api/examples/default.json) to its end time,
reads the CLI's summary (particles, steps, wall time, solid sub-steps, crossings, fluid
particles put back out of the leaflet) and the
result's tip trajectory, writes tests/bench/results/paper_case.json and the paper's figures
(tests/bench/paper_figures.py) into docs/img/paper_period/.

Convergence: the same scene to t = T/4 with the leaflet's spacing at 1/2, 1/3 and 1/4 of its
thickness (2, 3 and 4 particles across; --across) and the fluid's four times that (1, 0.667
and 0.5 mm for the paper's 0.5 mm leaflet); prints the tip displacement at T/4 at each and the
observed order p of the finest three, the root of (d1 - d2) / (d2 - d3) = (h1^p - h2^p) /
(h2^p - h3^p); each coarser run's tip trajectory error against the finest run's (RMS over the
outputs, of the finest run's largest displacement); the same for WCSPH (--wcsph-across, at
--wcsph-sound-speed) sub-cycled and, at its coarsest level, not, against ISPH's finest run;
runs ISPH's coarsest level with the solid not sub-cycled and keeps how it ends; writes
tests/bench/results/paper_convergence.json and the error-against-wall-time chart of the
paper's case (issue 6), docs/img/paper_error_vs_wall_time.png (--chart).

Periods (--periods N): the scene to N periods of its inlet; per period the tip's extremes and
how far its trajectory lies from the period before at the same phase (largest and RMS, in %
of the period's range of tip positions); tests/bench/results/paper_periods.json, no figures.
Needs Debian's python3-h5py and python3-numpy (and matplotlib for the figures).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from speed_accuracy import machine_line  # the same machine line as the other charts

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def elastic_frames(path):
    """(t, ids, positions) of the elastic particles in each complete output, in order."""
    with h5py.File(path, "r") as f:
        s = f["snapshots"]
        el = json.loads(f.attrs["kinds"])["elastic"]
        for i in range(int(s.attrs["frames_complete"])):
            g = s["%06d" % i]
            k = g["kind"][()] == el
            yield g.attrs["time"], g["id"][()][k], g["position"][()][k]


def tip_track(path):
    """(t, x, y) of the elastic particle farthest from the clamp at t = 0 (highest y)."""
    rows, tip = [], None
    for t, ids, x in elastic_frames(path):
        if tip is None:
            tip = ids[np.argmax(x[:, 1])]
        rows.append((t, *x[ids == tip][0]))
    return np.array(rows)


def run(exe, scene, out, threads):
    """Runs the CLI; returns its summary numbers and the exit status."""
    p = subprocess.run([exe, "run", scene, "-o", out, "--threads", str(threads)],
                       capture_output=True, text=True)
    text = p.stdout + p.stderr.replace("\r", "\n")
    m = re.search(r"(\d+) particles, (\d+) steps, t = ([\d.e+-]+) s, ([\d.]+) s wall", text)
    if not m:
        sys.exit("no summary from %s:\n%s" % (exe, text[-2000:]))
    r = {"particles": int(m.group(1)), "steps": int(m.group(2)), "t_end": float(m.group(3)),
         "wall_s": float(m.group(4)), "exit": p.returncode}
    m = re.search(r"(\d+) solid sub-steps, (\d+) fluid particles crossed", text)
    if m:
        r["solid_substeps"], r["crossings"] = int(m.group(1)), int(m.group(2))
    m = re.search(r"(\d+) put back out of one", text)
    if m:
        r["put_back"] = int(m.group(1))
    m = re.search(r"within 2h of them at most ([\d.]+)% off rho0", text)
    if m:
        r["exchange_density_peak_pct"] = float(m.group(1))
    m = re.search(r'"message": "([^"]*)"', text)
    if m:
        r["diagnosis"] = m.group(1)
    return r


def period(a, results):
    out_h5 = os.path.join(a.work, "period.h5")
    r = run(a.exe, a.scene, out_h5, a.threads)
    with open(a.scene) as f:
        scene = json.load(f)
    tr = tip_track(out_h5)
    r.update(scene=os.path.relpath(a.scene, ROOT), threads=a.threads,
             fluid_dx=scene["resolution"]["dx"], solid_dx=scene["bodies"][0].get("dx"),
             tip_max_downstream_mm=1e3 * float(np.max(tr[:, 1] - tr[0, 1])),
             tip_max_upstream_mm=1e3 * float(np.min(tr[:, 1] - tr[0, 1])),
             tip=[[float(v) for v in row] for row in tr])
    print("period: %d particles, %d steps, t = %.3f s, %.0f s wall (%d thread%s), "
          "%s solid sub-steps, %s crossings, %s put back%s" %
          (r["particles"], r["steps"], r["t_end"], r["wall_s"], a.threads,
           "" if a.threads == 1 else "s", r.get("solid_substeps"), r.get("crossings"),
           r.get("put_back"),
           "; stopped: " + r["diagnosis"] if "diagnosis" in r else ""))
    print("tip: %.1f mm downstream at most, %.1f mm upstream at most" %
          (r["tip_max_downstream_mm"], -r["tip_max_upstream_mm"]))
    results["period"] = r
    subprocess.run([sys.executable, os.path.join(HERE, "paper_figures.py"), out_h5, "--out",
                    a.figures, "--times", "0.1", "0.25", "0.45", "0.6", "0.75", "0.9"],
                   check=False)


def observed_order(h, d):
    """p with (d1 - d2) / (d2 - d3) = (h1^p - h2^p) / (h2^p - h3^p), by bisection on
    [0.05, 8]; None when the differences change sign (no monotone convergence)."""
    if (d[0] - d[1]) * (d[1] - d[2]) <= 0:
        return None
    target = (d[0] - d[1]) / (d[1] - d[2])

    def f(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - target

    lo, hi = 0.05, 8.0
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def quarter_period_scene(base, across, method=None):
    """The scene to T/4 with `across` solid particles across the leaflet and the fluid's
    spacing four times the solid's; outputs every T/20."""
    T = base["domain"]["left"]["velocity"]["period"]
    shape = base["bodies"][0]["shape"]
    thickness = min(shape["max"][0] - shape["min"][0], shape["max"][1] - shape["min"][1])
    dx = 4 * thickness / across
    s = json.loads(json.dumps(base))
    s["resolution"]["dx"] = dx
    s["bodies"][0]["dx"] = dx / 4
    s["time"]["end"] = T / 4
    s["time"]["output_interval"] = T / 20
    s.setdefault("method", {}).update(method or {})
    # A clamp may reach at most 4 dx into the wall below; the default one reaches 2 mm, which
    # holds no leaflet particle (the leaflet starts at y = 0): finer levels keep 4 dx of it.
    clamp = s["bodies"][0].get("clamp")
    if clamp and clamp.get("type") == "rectangle" and shape["min"][1] >= 0:
        clamp["min"][1] = max(clamp["min"][1], -3.99 * dx)
    return s, dx


def ladder(a, base, across_list, method=None, tag="conv"):
    """The scene to T/4 at each level of `across_list` with `method` added; the runs' rows."""
    T = base["domain"]["left"]["velocity"]["period"]
    rows = []
    for across in across_list:
        s, dx = quarter_period_scene(base, across, method)
        sp = os.path.join(a.work, "%s_%g.json" % (tag, dx))
        with open(sp, "w") as f:
            json.dump(s, f)
        h5 = sp[:-5] + ".h5"
        r = run(a.exe, sp, h5, a.threads)
        r.update(across=across, fluid_dx=dx, solid_dx=dx / 4, method=method or {})
        rows.append(r)
        if "diagnosis" in r:
            print("%s, dx %.3f mm: %d particles, stopped at t = %.4f s after %d steps: %s" %
                  (tag, dx * 1e3, r["particles"], r["t_end"], r["steps"], r["diagnosis"]))
            continue
        tr = tip_track(h5)
        r["tip"] = tr
        k = int(np.argmin(np.abs(tr[:, 0] - T / 4)))
        r.update(t=float(tr[k, 0]), tip_dx_mm=1e3 * float(tr[k, 1] - tr[0, 1]),
                 tip_dy_mm=1e3 * float(tr[k, 2] - tr[0, 2]))
        print("%s, dx %.3f mm: %d particles, %d steps, %.0f s wall, tip at t = %.3f s: "
              "(%+.3f, %+.3f) mm" % (tag, dx * 1e3, r["particles"], r["steps"], r["wall_s"],
                                    r["t"], r["tip_dx_mm"], r["tip_dy_mm"]), flush=True)
    return rows


def convergence(a, results):
    with open(a.scene) as f:
        base = json.load(f)
    rows = ladder(a, base, a.across)
    order = None
    if len(rows) >= 3 and all("tip_dx_mm" in r for r in rows[-3:]):
        d = [r["tip_dx_mm"] for r in rows[-3:]]
        order = observed_order([r["fluid_dx"] for r in rows[-3:]], d)
        print("observed order of the tip's x displacement at T/4: %s (differences %.3f, %.3f mm)"
              % ("%.2f" % order if order is not None else "undefined", d[0] - d[1], d[1] - d[2]))
    else:
        print("observed order: not measured (%s)" % ("a run stopped before T/4" if len(rows) >= 3
                                                     else "needs three levels"))
    trajectory_errors(rows[:-1], rows[-1])
    # WCSPH on the same ladder (its sound speed given: checkRunnable asks for one with elastic
    # bodies), sub-cycled and, at the coarsest level, not; errors against ISPH's finest run.
    wcsph = {"scheme": "wcsph", "sound_speed": a.wcsph_sound_speed}
    wrows = ladder(a, base, a.wcsph_across, wcsph, "wcsph") if a.wcsph_across else []
    if a.wcsph_across:
        wrows += ladder(a, base, [min(a.wcsph_across)], dict(wcsph, solid_substeps="off"),
                        "wcsph_off")
    trajectory_errors(wrows, rows[-1])
    others = other_options(a, base)
    for r in rows + wrows:
        if "tip" in r:
            r["tip"] = [[float(v) for v in row] for row in r["tip"]]
    results["convergence"] = {"rows": rows, "observed_order": order, "threads": a.threads,
                              "wcsph_rows": wrows, "other_options": others}
    if a.chart:
        error_chart(rows, wrows, others, a.chart)


def trajectory_errors(rows, ref_row):
    """Each run's tip trajectory over [0, T/4] against the reference run's (ISPH's finest):
    the RMS over the outputs of the tip's distance from the reference's tip, relative to the
    reference's largest displacement (the paper's case has no analytic answer; issue 6)."""
    ref = ref_row.get("tip")
    if ref is None:
        return
    ref = np.asarray(ref)
    scale = float(np.max(np.hypot(ref[:, 1] - ref[0, 1], ref[:, 2] - ref[0, 2])))
    for r in rows:
        tr = r.get("tip")
        if tr is None or len(tr) != len(ref):
            continue
        tr = np.asarray(tr)
        d = np.hypot((tr[:, 1] - tr[0, 1]) - (ref[:, 1] - ref[0, 1]),
                     (tr[:, 2] - tr[0, 2]) - (ref[:, 2] - ref[0, 2]))
        r["trajectory_error"] = float(np.sqrt(np.mean(d ** 2)) / scale)
        print("%s %d across: tip trajectory to T/4 off the %d-across ISPH run's by %.2f%% (RMS, "
              "of its largest displacement %.2f mm), %.0f s wall" %
              (json.dumps(r.get("method") or "ISPH"), r["across"], ref_row["across"],
               100 * r["trajectory_error"], 1e3 * scale, r["wall_s"]))


def other_options(a, base):
    """The chart's option that does not reach T/4 at the coarsest level: ISPH with the solid
    not sub-cycled (method.solid_substeps "off"). Run, and where it stops, the solver's own
    words are kept for the chart."""
    out = []
    for name, label, method in (("off", "ISPH, solid_substeps off", {"solid_substeps": "off"}),):
        s, dx = quarter_period_scene(base, min(a.across), method)
        sp = os.path.join(a.work, "other_%s.json" % name)
        with open(sp, "w") as f:
            json.dump(s, f)
        p = subprocess.run([a.exe, "run", sp, "-o", sp[:-5] + ".h5", "--threads",
                            str(a.threads)], capture_output=True, text=True)
        text = p.stdout + p.stderr.replace("\r", "\n")
        m = re.search(r'"message": "([^"]*)"', text)
        refused = re.search(r"invalid scene:\s*\n\s*(.*)", text)
        what = (m.group(1) if m else refused.group(1).strip() if refused else
                "finished" if p.returncode == 0 else "exit %d" % p.returncode)
        out.append({"option": label, "across": min(a.across), "exit": p.returncode,
                    "outcome": what})
        print("%s, %d across: %s" % (label, min(a.across), what))
    return out


def error_chart(rows, wrows, others, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.6))
    curves = [("ISPH, solid sub-cycled (default)", "o-", rows[:-1])]
    if wrows:
        c0 = wrows[0]["method"]["sound_speed"]
        curves += [("WCSPH (c0 = %g m/s), solid sub-cycled" % c0, "s-",
                    [r for r in wrows if r["method"].get("solid_substeps") != "off"]),
                   ("WCSPH (c0 = %g m/s), solid not sub-cycled" % c0, "D",
                    [r for r in wrows if r["method"].get("solid_substeps") == "off"])]
    for label, style, rs in curves:
        pts = [r for r in rs if "trajectory_error" in r]
        if not pts:
            continue
        ax.loglog([r["wall_s"] for r in pts], [100 * r["trajectory_error"] for r in pts], style,
                  label=label)
        for r in pts:
            ax.annotate("%d across" % r["across"], (r["wall_s"], 100 * r["trajectory_error"]),
                        fontsize=8, textcoords="offset points", xytext=(4, 4))
    ax.axvline(rows[-1]["wall_s"], color="k", lw=0.8, ls=":",
               label="reference: %d across (%.0f s)" % (rows[-1]["across"], rows[-1]["wall_s"]))
    note = "\n".join("%s, %d across: %s" % (o["option"], o["across"], o["outcome"][:90])
                      for o in others)
    ax.text(0.02, 0.02, note, transform=ax.transAxes, fontsize=7, va="bottom")
    ax.set_ylim(0.5, 100)
    ax.set_xlabel("wall time to T/4, 1 thread (s)")
    ax.set_ylabel("tip trajectory error to T/4 (% of largest displacement)")
    ax.set_title("The paper's case (default scene), against ISPH's finest run. %s" % machine_line(),
                 fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    print("wrote %s" % path)


def cycle_difference(tr, T):
    """Per period (from t = 0): the tip's extremes along the flow (mm, off its start), and how
    far each period's trajectory lies from the one before at the same phase: the largest and
    the RMS distance over its outputs, in % of that period's range of tip positions."""
    t, x = tr[:, 0], tr[:, 1:]
    rows = []
    k = 0
    while True:
        m = (t >= k * T - 1e-9) & (t <= (k + 1) * T + 1e-9)
        if m.sum() < 2 or t[m][-1] < (k + 1) * T - 1e-9:
            break
        row = {"period": k + 1,
               "tip_downstream_mm": 1e3 * float(np.max(x[m, 0] - x[0, 0])),
               "tip_upstream_mm": -1e3 * float(np.min(x[m, 0] - x[0, 0]))}
        if k > 0:
            prev = [int(np.argmin(np.abs(t - (ti - T)))) for ti in t[m]]
            d = np.hypot(*(x[m] - x[prev]).T)
            span = np.ptp(x[m, 0])
            row["max_off_previous_pct"] = 100 * float(d.max() / span)
            row["rms_off_previous_pct"] = 100 * float(np.sqrt(np.mean(d * d)) / span)
        rows.append(row)
        k += 1
    return rows


def periods_chart(tr, T, r, path):
    """The tip's x displacement against the phase t/T, one curve per period, and the inflow."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t, x = tr[:, 0], 1e3 * (tr[:, 1] - tr[0, 1])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for k in range(int(np.ceil(t[-1] / T - 1e-9))):
        m = (t >= k * T - 1e-9) & (t <= (k + 1) * T + 1e-9)
        ax.plot(t[m] / T - k, x[m], lw=1.2, label="period %d" % (k + 1))
    ph = np.linspace(0, 1, 200)
    ax2 = ax.twinx()
    ax2.plot(ph, 0.1 * np.sin(2 * np.pi * ph), "k:", lw=0.8)
    ax2.set_ylabel("inflow u = 0.1 sin(2 pi t / T) (m/s, dotted)")
    ax.set_xlabel("phase t / T")
    ax.set_ylabel("leaflet tip, x displacement (mm)")
    ax.set_title("Default scene, %d periods: %d particles, %d steps, %.0f s on %d thread%s. %s" %
                 (r["periods"], r["particles"], r["steps"], r["wall_s"], r["threads"],
                  "" if r["threads"] == 1 else "s", machine_line()), fontsize=7)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote %s" % path)


def periods(a, results):
    """--periods N: the scene run for N periods of its inlet; is the answer periodic, and does
    the run stay stable over N times the steps?"""
    with open(a.scene) as f:
        scene = json.load(f)
    T = scene["domain"]["left"]["velocity"]["period"]
    scene["time"]["end"] = a.periods * T
    path = os.path.join(a.work, "periods.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    out_h5 = os.path.join(a.work, "periods.h5")
    r = run(a.exe, path, out_h5, a.threads)
    tr = tip_track(out_h5)
    r.update(scene=os.path.relpath(a.scene, ROOT), periods=a.periods, threads=a.threads,
             cycles=cycle_difference(tr, T))
    if a.periods_chart:
        periods_chart(tr, T, r, a.periods_chart)
    print("%d periods: %d particles, %d steps, t = %.3f s, %.0f s wall (%d thread%s), "
          "%s crossings, %s put back, exchange layer's density peak %s%%%s" %
          (a.periods, r["particles"], r["steps"], r["t_end"], r["wall_s"], a.threads,
           "" if a.threads == 1 else "s", r.get("crossings"), r.get("put_back"),
           r.get("exchange_density_peak_pct"),
           "; stopped: " + r["diagnosis"] if "diagnosis" in r else ""))
    print("| period | tip downstream (mm) | tip upstream (mm) | off the period before: max | rms |")
    print("|---:|---:|---:|---:|---:|")
    for c in r["cycles"]:
        print("| %d | %.2f | %.2f | %s | %s |" % (
            c["period"], c["tip_downstream_mm"], c["tip_upstream_mm"],
            "%.2f%%" % c["max_off_previous_pct"] if "max_off_previous_pct" in c else "—",
            "%.2f%%" % c["rms_off_previous_pct"] if "rms_off_previous_pct" in c else "—"))
    results["periods"] = r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "solver", "mitralsph"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "api", "examples", "default.json"))
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--convergence", action="store_true", help="tip at T/4 at three resolutions")
    ap.add_argument("--across", type=int, nargs="+", default=[2, 3, 4],
                    help="--convergence: solid particles across the leaflet, coarse to fine")
    ap.add_argument("--wcsph-across", type=int, nargs="*", default=[2, 3, 4],
                    help="--convergence: the WCSPH ladder (none: no WCSPH runs)")
    ap.add_argument("--wcsph-sound-speed", type=float, default=20.0,
                    help="--convergence: WCSPH's c0 (m/s)")
    ap.add_argument("--chart", default=os.path.join(ROOT, "docs", "img",
                                                    "paper_error_vs_wall_time.png"),
                    help="--convergence: the error-against-wall-time chart ('' for none)")
    ap.add_argument("--periods", type=int, default=1,
                    help="run the scene for N periods of its inlet (no figures): periodicity")
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "img", "paper_period"))
    ap.add_argument("--periods-chart", default=os.path.join(ROOT, "docs", "img",
                                                            "paper_periods_tip.png"),
                    help="--periods: the tip's trajectory per period against the phase "
                         "('' for none)")
    ap.add_argument("--work", default=tempfile.mkdtemp(prefix="mitralsph_paper_"))
    a = ap.parse_args()
    if not os.path.exists(a.exe):
        sys.exit("needs %s (build first, or --exe)" % a.exe)
    os.makedirs(a.work, exist_ok=True)
    results = {}
    if a.convergence:
        name, what = "paper_convergence.json", convergence
    elif a.periods > 1:
        name, what = "paper_periods.json", periods
    else:
        name, what = "paper_case.json", period
    what(a, results)
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    with open(os.path.join(HERE, "results", name), "w") as f:
        json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
