"""Figures from a result file: the leaflet at several stages of the pulse (the paper's Fig. 4),
the velocity field as arrows (Fig. 5), tip displacement and body forces against time; and a
study's summary number against a swept parameter. matplotlib is imported on first use, with
the Agg backend when there is no display."""
import os

from .results import Result


def _pyplot():
    import matplotlib

    if not os.environ.get("DISPLAY") and not os.environ.get("MPLBACKEND"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _note(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes)


def leaflet_stages(result, ax, stages=6):
    """Elastic particles at `stages` frames spread over the run, walls in grey (Fig. 4)."""
    import numpy as np

    n = result.frame_count()
    picks = sorted(set(np.linspace(0, n - 1, min(stages, n)).round().astype(int))) if n else []
    cmap = _pyplot().get_cmap("viridis")
    drew = False
    for i, k in enumerate(picks):
        f = result.frame(k)
        if i == 0:
            walls = f["kind"] == result.kinds["wall"]
            ax.scatter(*f["position"][walls].T, s=1, c="0.75", label="walls")
        el = f["kind"] == result.kinds["elastic"]
        if el.any():
            ax.scatter(*f["position"][el].T, s=2, color=cmap(i / max(1, len(picks) - 1)),
                       label=f"t = {f['time']:.3g} s")
            drew = True
    if not drew:
        _note(ax, "no elastic body in this run")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Leaflet at stages of the pulse")
    if drew:
        ax.legend(fontsize="small", markerscale=4)


def velocity_field(result, ax, frame=None, max_arrows=2000):
    """Fluid velocity as arrows coloured by speed at `frame` (default: the middle one)."""
    import numpy as np

    n = result.frame_count()
    if n == 0:
        _note(ax, "no frames")
        return
    f = result.frame(n // 2 if frame is None else frame)
    fluid = f["kind"] == result.kinds["fluid"]
    if not fluid.any():
        _note(ax, "no fluid in this run")
        return
    x, v = f["position"][fluid], f["velocity"][fluid]
    step = max(1, len(x) // max_arrows)
    x, v = x[::step], v[::step]
    speed = np.hypot(v[:, 0], v[:, 1])
    q = ax.quiver(x[:, 0], x[:, 1], v[:, 0], v[:, 1], speed, cmap="plasma")
    _pyplot().colorbar(q, ax=ax, label="|u| (m/s)")
    solid = ~fluid
    ax.scatter(*f["position"][solid].T, s=1, c="0.6")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"Velocity at t = {f['time']:.3g} s")


def tip_displacement(result, ax):
    """|tip(t) - tip(0)| of each elastic body against time."""
    import numpy as np

    drew = False
    for b in result.scene.get("bodies", []):
        if b.get("kind") != "elastic":
            continue
        track = result.tip(b["name"])
        if track is None or len(track[1]) == 0:
            continue
        t, tip = track
        ax.plot(t, np.linalg.norm(tip - tip[0], axis=1) * 1e3, label=b["name"])
        drew = True
    if not drew:
        _note(ax, "no elastic body with a clamp")
    else:
        ax.legend()
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tip displacement (mm)")
    ax.set_title("Tip displacement")


def body_forces(result, ax):
    """The fluid's force on each body (per unit depth) against time: |F|, Fx, Fy."""
    import numpy as np

    drew = False
    for name in result.bodies():
        t, F = result.series(name, "time"), result.series(name, "force")
        if t is None or F is None or len(t) == 0:
            continue
        ax.plot(t, np.hypot(F[:, 0], F[:, 1]), label=f"{name} |F|")
        ax.plot(t, F[:, 0], "--", label=f"{name} Fx")
        ax.plot(t, F[:, 1], ":", label=f"{name} Fy")
        drew = True
    if not drew:
        _note(ax, "no body force series in this run")
    else:
        ax.legend(fontsize="small")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("force (N/m)")
    ax.set_title("Force on each body")


def plot_result(path, outdir, stem=None):
    """Writes the four figures of a result file as PNGs into `outdir`; returns their paths."""
    plt = _pyplot()
    os.makedirs(outdir, exist_ok=True)
    stem = stem or os.path.splitext(os.path.basename(str(path)))[0]
    written = []
    with Result(path) as r:
        for name, draw in (("leaflet", leaflet_stages), ("velocity", velocity_field),
                           ("tip", tip_displacement), ("forces", body_forces)):
            fig, ax = plt.subplots(figsize=(8, 5))
            draw(r, ax)
            fig.tight_layout()
            out = os.path.join(outdir, f"{stem}-{name}.png")
            fig.savefig(out, dpi=120)
            plt.close(fig)
            written.append(out)
    return written


def plot_study(rows, x, y, path, logx=True, xlabel=None, ylabel=None, title=None):
    """Plots column `y` against column `x` of study rows (Client.study_table as a list of
    dicts), jobs without a number left out; writes `path` and returns the points drawn."""
    plt = _pyplot()
    pts = sorted((float(r[x]), float(r[y])) for r in rows
                 if r.get(x) is not None and r.get(y) is not None)
    if not pts:
        raise ValueError(f"no row has both {x} and {y}; did the jobs succeed?")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-")
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(xlabel or x)
    ax.set_ylabel(ylabel or y)
    ax.set_title(title or f"{y} against {x}")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return pts
