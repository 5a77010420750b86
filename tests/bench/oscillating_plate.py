#!/usr/bin/python3
"""Oscillating elastic plate: period convergence over H/dx (Gray, Monaghan & Swift 2001).

Runs the validation test `OscillatingPlate.OscillatesRegularlyAndKeepsItsAmplitude` (or, with
--formulation total_lagrangian, `OscillatingPlate.TotalLagrangianPeriodWithin3PercentOfThinPlateTheory`; the scene and
initial bending-mode velocity live in tests/validation/oscillating_plate/) at H/dx = 5, 10, 20
through MITRALSPH_PLATE_H_OVER_DX, reads the PLATE_RESULT line it prints (period, decay per
period, amplitude, particles, steps, wall time) and tabulates the period's error against the
thin-plate value T = 0.2541 s with its observed order.

A benchmark, not a test: it never fails on a number (a resolution outside the test's 3%
tolerance still reports its period). See tests/bench/README.md.
"""
import argparse
import json
import math
import os
import platform
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
T_THEORY = 0.2541


TESTS = {"updated_lagrangian": "OscillatingPlate.OscillatesRegularlyAndKeepsItsAmplitude",
         "total_lagrangian": "OscillatingPlate.TotalLagrangianPeriodWithin3PercentOfThinPlateTheory"}


def run(exe, res, threads, formulation):
    # Coarse plates swing slower: 2.5 periods keep three tip zero crossings at H/dx = 5.
    env = dict(os.environ, MITRALSPH_PLATE_H_OVER_DX=str(res), MITRALSPH_TEST_THREADS=str(threads),
               MITRALSPH_PLATE_PERIODS="2.5" if res < 10 else "1.8")
    p = subprocess.run([exe, "--gtest_filter=" + TESTS[formulation]],
                       env=env, capture_output=True, text=True)
    m = re.search(r"PLATE_RESULT (\{.*\})", p.stdout)
    if not m:
        sys.exit(f"H/dx = {res}: no PLATE_RESULT line\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    return json.loads(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolutions", type=int, nargs="+", default=[5, 10, 20])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "tests", "mitralsph_validation_tests"))
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--formulation", choices=sorted(TESTS), default="updated_lagrangian",
                    help="material.formulation of the plate (the test that runs it)")
    a = ap.parse_args()
    rows = [run(a.exe, r, a.threads, a.formulation) for r in a.resolutions]
    print(f"{'H/dx':>5} {'particles':>9} {'steps':>7} {'wall s':>7} {'period s':>9} "
          f"{'error':>8} {'decay/T':>8} {'amplitude m':>11} {'min d/dx':>8}")
    for r in rows:
        print(f"{r['h_over_dx']:>5} {r['particles']:>9} {r['steps']:>7} {r['wall_s']:>7.1f} "
              f"{r['period']:>9.4f} {100 * r['period_error']:>7.2f}% "
              f"{100 * r['decay_per_period']:>7.2f}% {r['amplitude']:>11.4f} "
              f"{r['min_pair_distance_dx']:>8.2f}")
    orders = []
    for r0, r1 in zip(rows, rows[1:]):
        e0, e1 = abs(r0["period_error"]), abs(r1["period_error"])
        if e0 > 0 and e1 > 0:
            orders.append(math.log(e0 / e1) / math.log(r1["h_over_dx"] / r0["h_over_dx"]))
    print("observed order of the period error between neighbouring resolutions:",
          ", ".join(f"{o:.2f}" for o in orders) or "n/a")
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    with open(os.path.join(HERE, "results", "oscillating_plate.json" if a.formulation == "updated_lagrangian"
                           else f"oscillating_plate_{a.formulation}.json"), "w") as f:
        json.dump({"theory_period": T_THEORY, "formulation": a.formulation, "runs": rows,
                   "orders": orders,
                   "threads": a.threads, "machine": platform.platform()}, f, indent=2)


if __name__ == "__main__":
    main()
