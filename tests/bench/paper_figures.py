#!/usr/bin/env /usr/bin/python3
"""Figures like the paper's from a result file of the leaflet case.

  /usr/bin/python3 tests/bench/paper_figures.py RESULT.h5 [--out docs/img] [--times 0.05 0.1 ...]

Writes leaflet_positions.png (the leaflet at several stages of the pulse, the paper's Fig. 4),
velocity_field.png (the velocity field as arrows around the leaflet, Fig. 5) and
tip_trajectory.png (tip displacement against time, with the inlet velocity).
Needs Debian's python3-h5py, python3-numpy and python3-matplotlib.
"""
import argparse
import json
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def frames(f):
    snaps = f["snapshots"]
    n = int(snaps.attrs["frames_complete"])
    return [snaps["%06d" % k] for k in range(n)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("result")
    ap.add_argument("--out", default="docs/img")
    ap.add_argument("--times", type=float, nargs="*", help="stages to draw (s); default: 6 evenly")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with h5py.File(a.result, "r") as f:
        kinds = json.loads(f.attrs["kinds"])
        scene = json.loads(f["scene"][()].decode())
        fr = frames(f)
        t = np.array([g.attrs["time"] for g in fr])
        el = kinds["elastic"]
        # Tip: the elastic particle farthest from the clamp (highest y at t = 0 for a
        # leaflet standing on the bottom wall).
        k0 = fr[0]["kind"][()]
        ids0 = fr[0]["id"][()][k0 == el]
        x0 = fr[0]["position"][()][k0 == el]
        tip_id = ids0[np.argmax(x0[:, 1])]
        tip = []
        for g in fr:
            ids = g["id"][()]
            tip.append(g["position"][()][ids == tip_id][0])
        tip = np.array(tip)

        times = [ts for ts in (a.times or list(np.linspace(t[0], t[-1], 6))) if ts <= t[-1]]
        L, H = scene["domain"]["length"], scene["domain"]["height"]
        # The view: from 25 mm upstream of the leaflet's root to 25 mm downstream (the leaflet
        # is 19 mm long and bends both ways over the pulse).
        root = 0.5 * (x0[:, 0].min() + x0[:, 0].max())
        x_lo, x_hi = max(0.0, root - 0.025), min(L, root + 0.025)
        fig, ax = plt.subplots(figsize=(8, 4))
        cmap = plt.get_cmap("viridis")
        for n, ts in enumerate(times):
            k = int(np.argmin(np.abs(t - ts)))
            g = fr[k]
            kk = g["kind"][()]
            p = g["position"][()][kk == el]
            ax.plot(p[:, 0] * 1e3, p[:, 1] * 1e3, ".", ms=1.5, color=cmap(n / max(1, len(times) - 1)),
                    label="t = %.3f s" % t[k])
        ax.set_xlim(x_lo * 1e3, x_hi * 1e3)
        ax.set_ylim(-1, H * 1e3 + 0.5)
        ax.axhline(0, color="k", lw=1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_title("Leaflet positions over the pulse")
        ax.legend(fontsize=7, markerscale=5, loc="upper right")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "leaflet_positions.png"), dpi=150)
        plt.close(fig)

        # Velocity field (arrows) at the stage of the largest downstream tip displacement and,
        # when the leaflet also bends upstream (the reversed flow), at the largest upstream one.
        stages = [int(np.argmax(tip[:, 0]))]
        if tip[:, 0].min() < tip[0, 0] - 1e-3:
            stages.append(int(np.argmin(tip[:, 0])))
        fig, axes = plt.subplots(len(stages), 1, figsize=(8, 3.6 * len(stages)), squeeze=False)
        for ax, k in zip(axes[:, 0], stages):
            g = fr[k]
            kk = g["kind"][()]
            p = g["position"][()]
            v = g["velocity"][()]
            fl = (kk == kinds["fluid"]) & (p[:, 0] > x_lo) & (p[:, 0] < x_hi)
            # At most ~2,500 arrows (a fine run has 8,000 particles in the view): every
            # n-th fluid particle by id, the same ones in every panel.
            ids = g["id"][()]
            stride = max(1, int(np.ceil(fl.sum() / 2500)))
            fl &= ids % stride == 0
            sp = np.hypot(v[fl, 0], v[fl, 1])
            q = ax.quiver(p[fl, 0] * 1e3, p[fl, 1] * 1e3, v[fl, 0], v[fl, 1], sp, cmap="plasma",
                          scale=None, width=0.0015)
            fig.colorbar(q, ax=ax, label="|u| (m/s)")
            s = kk == el
            ax.plot(p[s, 0] * 1e3, p[s, 1] * 1e3, "k.", ms=1)
            ax.set_aspect("equal")
            ax.set_xlim(x_lo * 1e3, x_hi * 1e3)
            ax.set_ylim(0, H * 1e3)
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            ax.set_title("Velocity field at t = %.3f s" % t[k])
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "velocity_field.png"), dpi=150)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.plot(t, (tip[:, 0] - tip[0, 0]) * 1e3, label="tip dx (mm)")
        ax.plot(t, (tip[:, 1] - tip[0, 1]) * 1e3, label="tip dy (mm)")
        inlet = scene["domain"]["left"]["velocity"]
        ax2 = ax.twinx()
        ax2.plot(t, inlet["amplitude"] * np.sin(2 * np.pi * t / inlet["period"]), "k--", lw=0.8)
        ax2.set_ylabel("inlet u (m/s), dashed")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("tip displacement (mm)")
        ax.legend(loc="lower left", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "tip_trajectory.png"), dpi=150)
        plt.close(fig)
        print("frames %d, t = %.3f..%.3f s, max tip displacement %.2f mm" %
              (len(fr), t[0], t[-1], 1e3 * np.max(np.hypot(*(tip - tip[0]).T))))


if __name__ == "__main__":
    main()
