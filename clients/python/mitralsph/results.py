"""Reading a result file (api/hdf5-layout.md) with h5py and numpy, imported on first use."""
import json
import math


def _h5py():
    import h5py
    return h5py


class Result:
    """An open result file. `with Result("out.h5") as r: r.frame(0)["position"]`."""

    def __init__(self, path):
        self.path = str(path)
        self.file = _h5py().File(self.path, "r")
        self.kinds = json.loads(self.file.attrs["kinds"])
        raw = self.file["scene"][()]
        self.scene = json.loads(raw.decode() if isinstance(raw, bytes) else raw)

    def close(self):
        self.file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def frame_names(self):
        snaps = self.file["snapshots"]
        done = int(snaps.attrs.get("frames_complete", len(snaps)))
        return sorted(snaps)[:done]

    def frame_count(self):
        return len(self.frame_names())

    def frame(self, k):
        """Frame k as a dict of numpy arrays plus its time and step (and, for elastic bodies
        in a fluid, leaflet_crossings and leaflet_put_back: counts since t = 0; for scenes with
        open sides, exchange_density_peak: the largest |rho/rho0 - 1| of the fluid within 2h
        of an inlet or outlet since t = 0)."""
        g = self.file["snapshots"][self.frame_names()[k]]
        out = {name: g[name][()] for name in g}
        out["time"] = float(g.attrs["time"])
        out["step"] = int(g.attrs["step"])
        for name in ("leaflet_crossings", "leaflet_put_back"):
            if name in g.attrs:
                out[name] = int(g.attrs[name])
        if "exchange_density_peak" in g.attrs:
            out["exchange_density_peak"] = float(g.attrs["exchange_density_peak"])
        return out

    def times(self):
        snaps = self.file["snapshots"]
        return [float(snaps[n].attrs["time"]) for n in self.frame_names()]

    def bodies(self):
        return sorted(self.file["bodies"]) if "bodies" in self.file else []

    def series(self, body, name):
        """/bodies/BODY/NAME as a numpy array, or None when the file has no such series."""
        key = f"bodies/{body}/{name}"
        return self.file[key][()] if key in self.file else None

    def tip(self, body):
        """(times, tip positions T x 2) of an elastic body: /bodies/BODY/tip when the file
        has it, else the id-matched particle farthest from the clamp at frame 0, followed
        through the snapshots."""
        import numpy as np

        stored = self.series(body, "tip")
        if stored is not None:
            return self.series(body, "time"), np.asarray(stored)
        spec = next((b for b in self.scene.get("bodies", []) if b.get("name") == body), None)
        if spec is None or spec.get("kind") != "elastic" or not spec.get("clamp"):
            return None
        f0 = self.frame(0)
        elastic = f0["kind"] == self.kinds["elastic"]
        x0, ids = f0["position"][elastic], f0["id"][elastic]
        margin = self._margin(spec)
        mine = np.array([shape_distance(spec["shape"], p) <= margin for p in x0], dtype=bool)
        if not mine.any():
            return None
        d = np.array([shape_distance(spec["clamp"], p) for p in x0[mine]])
        tip_id = ids[mine][int(np.argmax(d))]
        times, tips = [], []
        for k in range(self.frame_count()):
            f = self.frame(k)
            hit = np.nonzero(f["id"] == tip_id)[0]
            if len(hit):
                times.append(f["time"])
                tips.append(f["position"][hit[0]])
        return np.asarray(times), np.asarray(tips)

    def _margin(self, spec):
        # A body's particles lie on its own lattice, at most half a spacing outside its shape.
        dx = spec.get("dx") or self.scene.get("resolution", {}).get("dx", 0.0)
        return 0.5 * float(dx)

    def clamp_anchor(self, body):
        """Centroid of the body's particles inside its clamp at frame 0 (they never move)."""
        import numpy as np

        spec = next((b for b in self.scene.get("bodies", []) if b.get("name") == body), None)
        if spec is None or not spec.get("clamp"):
            return None
        f0 = self.frame(0)
        x0 = f0["position"][f0["kind"] == self.kinds["elastic"]]
        inside = [p for p in x0 if shape_distance(spec["clamp"], p) <= 0
                  and shape_distance(spec["shape"], p) <= self._margin(spec)]
        return np.mean(inside, axis=0) if inside else None


def shape_distance(shape, p):
    """Signed distance from point p to a scene shape (negative inside): rectangle, circle,
    polygon."""
    x, y = float(p[0]), float(p[1])
    t = shape.get("type")
    if t == "rectangle":
        (x0, y0), (x1, y1) = shape["min"], shape["max"]
        dx = max(x0 - x, 0.0, x - x1)
        dy = max(y0 - y, 0.0, y - y1)
        if dx > 0 or dy > 0:
            return math.hypot(dx, dy)
        return -min(x - x0, x1 - x, y - y0, y1 - y)
    if t == "circle":
        cx, cy = shape["center"]
        return math.hypot(x - cx, y - cy) - shape["radius"]
    if t == "polygon":
        pts = shape["points"]
        inside = False
        d = math.inf
        for i in range(len(pts)):
            (ax, ay), (bx, by) = pts[i], pts[(i + 1) % len(pts)]
            if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
                inside = not inside
            ex, ey = bx - ax, by - ay
            s = max(0.0, min(1.0, ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey or 1)))
            d = min(d, math.hypot(x - ax - s * ex, y - ay - s * ey))
        return -d if inside else d
    raise ValueError(f"unknown shape type {t!r}")
