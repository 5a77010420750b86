#!/usr/bin/env python3
"""Sweeps the leaflet's shear modulus G over a decade and plots its peak opening angle
against G.

    mitralsph-server --data /tmp/mitralsph &        # a local server on 127.0.0.1:8080
    .venv/bin/python clients/python/examples/shear_modulus_study.py -o opening.png

By default it runs the default scene (the paper's leaflet in a pulsed channel) at the test
resolution (fluid 1 mm, leaflet 0.25 mm) over the first 0.1 s of the opening phase, so that a
laptop finishes the five jobs in about a minute (the default scene does not run a full period
yet: see the README); --base takes another scene (--end 0, --dx 0 and --solid-dx 0 keep the
scene's own values). The table is written beside the plot as CSV.
"""
import argparse
import json
import sys

import mitralsph
from mitralsph.plots import plot_study

POINTER = "/bodies/0/material/shear_modulus"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--url", default="http://127.0.0.1:8080")
    p.add_argument("--base", help="scene JSON file (default: the server's default scene)")
    p.add_argument("--g-min", type=float, default=1.2e5, help="Pa (default %(default)g)")
    p.add_argument("--g-max", type=float, default=1.2e6, help="Pa (default %(default)g)")
    p.add_argument("--points", type=int, default=5)
    p.add_argument("--end", type=float, default=0.1, help="time.end, s (0: keep the scene's)")
    p.add_argument("--dx", type=float, default=1e-3, help="resolution.dx, m (0: keep)")
    p.add_argument("--solid-dx", type=float, default=2.5e-4,
                   help="the bodies' own spacing, m (0: keep)")
    p.add_argument("--body", help="body name (default: the scene's first body)")
    p.add_argument("--timeout", type=float, default=3600)
    p.add_argument("-o", "--output", default="opening_vs_shear_modulus.png")
    a = p.parse_args(argv)

    base = {}
    if a.base:
        with open(a.base) as f:
            base = json.load(f)
    if a.end > 0:
        base.setdefault("time", {})["end"] = a.end
    if a.dx > 0:
        base.setdefault("resolution", {})["dx"] = a.dx
    n = max(2, a.points)

    with mitralsph.Client(a.url) as c:
        if a.solid_dx > 0:
            # Arrays replace whole in a merge patch: the bodies come from the base scene, or
            # from the server's defaults, each with its spacing set.
            bodies = base.get("bodies", c.defaults()["bodies"]) or []
            base["bodies"] = [dict(b, dx=a.solid_dx) for b in bodies]
        return run_study(c, a, base, n)


def run_study(c, a, base, n):
    """Submits the sweep, waits for it, writes the CSV and the plot; 0 if every job ran."""
    ratio = (a.g_max / a.g_min) ** (1.0 / (n - 1))
    values = [a.g_min * ratio ** k for k in range(n)]
    study = c.study(base, sweep={POINTER: values}, tags=["shear-modulus-study"])
    print(f"study {study['id']}: {len(study['jobs'])} jobs", file=sys.stderr)
    study = c.wait_study(study["id"], timeout=a.timeout)
    rows = c.study_table(study["id"], dataframe=False)
    csv_path = a.output.rsplit(".", 1)[0] + ".csv"
    with open(csv_path, "w") as f:
        f.write(c.study_csv(study["id"]))
    body = a.body or c.scene(rows[0]["id"])["bodies"][0]["name"]

    failed = [r for r in rows if r["status"] != "succeeded"]
    for r in failed:
        print(f"job {r['id']} ({POINTER} = {r[POINTER]:g}) {r['status']}", file=sys.stderr)
    pts = plot_study(rows, POINTER, f"{body}.max_opening_angle_deg", a.output,
                     xlabel="shear modulus G (Pa)", ylabel="peak opening angle (deg)",
                     title=f"{body}: peak opening against G")
    for g, angle in pts:
        print(f"G = {g:10.4g} Pa   peak opening = {angle:8.3f} deg")
    print(f"wrote {a.output} and {csv_path}", file=sys.stderr)
    return 0 if not failed else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except mitralsph.ApiError as e:  # e.g. a scene this server cannot run yet
        print(f"the server refused: {e}", file=sys.stderr)
        sys.exit(3)
    except mitralsph.ServerUnreachable as e:
        print(e, file=sys.stderr)
        sys.exit(4)
