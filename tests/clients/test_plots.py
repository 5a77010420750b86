"""Plots and result reading on real result files: a solid-only plate bending under a body
force (elastic body, tip from the snapshots) and a fluid-only channel; the study plot."""
import numpy as np
import pytest

from client_support import plate_scene, tiny_scene

import mitralsph
from mitralsph.plots import (_pyplot, body_forces, leaflet_stages, plot_result, plot_study,
                             tip_displacement, velocity_field)
from mitralsph.results import Result, shape_distance


@pytest.fixture(scope="module")
def plate_result(server, tmp_path_factory):
    c = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    job = c.submit(plate_scene(end=0.1))
    assert c.wait(job["id"], timeout=300, progress=False)["status"] == "succeeded"
    return c.download(job["id"], tmp_path_factory.mktemp("plate") / "plate.h5")


@pytest.fixture(scope="module")
def channel_result(server, tmp_path_factory):
    c = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    job = c.submit(tiny_scene())
    assert c.wait(job["id"], timeout=300, progress=False)["status"] == "succeeded"
    return c.download(job["id"], tmp_path_factory.mktemp("chan") / "chan.h5")


def test_shape_distance():
    rect = {"type": "rectangle", "min": [0, 0], "max": [2, 1]}
    assert shape_distance(rect, (1, 0.5)) == pytest.approx(-0.5)
    assert shape_distance(rect, (3, 0.5)) == pytest.approx(1.0)
    assert shape_distance(rect, (3, 2)) == pytest.approx(np.hypot(1, 1))
    circle = {"type": "circle", "center": [0, 0], "radius": 1}
    assert shape_distance(circle, (2, 0)) == pytest.approx(1.0)
    square = {"type": "polygon", "points": [[0, 0], [1, 0], [1, 1], [0, 1]]}
    assert shape_distance(square, (0.5, 0.25)) == pytest.approx(-0.25)
    assert shape_distance(square, (0.5, -1)) == pytest.approx(1.0)


def test_tip_follows_the_free_end(plate_result):
    with Result(plate_result) as r:
        t, tip = r.tip("plate")
        f0 = r.frame(0)
        assert len(t) == r.frame_count() >= 5
        # The tip at t = 0 is the plate particle farthest from the clamp: on its free end.
        el = f0["position"][f0["kind"] == r.kinds["elastic"]]
        assert tip[0][0] == pytest.approx(el[:, 0].max())
        # Under the downward body force the free end goes down, and only down to start with.
        drop = tip[0][1] - tip[:, 1]
        assert drop[-1] > 0 and drop.max() > 1e-4
        anchor = r.clamp_anchor("plate")
        assert anchor is not None and anchor[0] < 0.02


def test_plots_draw_the_data(plate_result, channel_result, tmp_path):
    plt = _pyplot()
    with Result(plate_result) as r:
        fig, ax = plt.subplots()
        leaflet_stages(r, ax, stages=4)
        assert len(ax.collections) == 1 + 4  # walls, then one scatter per stage
        fig, ax = plt.subplots()
        tip_displacement(r, ax)
        (line,) = ax.get_lines()
        t, tip = r.tip("plate")
        assert np.allclose(line.get_ydata(), 1e3 * np.linalg.norm(tip - tip[0], axis=1))
        fig, ax = plt.subplots()
        velocity_field(r, ax)
        assert "no fluid" in ax.texts[0].get_text()
    with Result(channel_result) as r:
        fig, ax = plt.subplots()
        velocity_field(r, ax)
        assert len(ax.collections) >= 1 and ax.collections[0].U.size > 0
        fig, ax = plt.subplots()
        body_forces(r, ax)  # the channel has no bodies
        assert "no body force" in ax.texts[0].get_text()
    plt.close("all")
    paths = plot_result(plate_result, tmp_path / "figs")
    assert len(paths) == 4
    for p in paths:
        img = plt.imread(p)
        assert img.std() > 0.01, f"{p} is blank"


def test_plot_study_orders_points_and_refuses_empty(tmp_path):
    rows = [{"g": 3.0, "a": 1.0}, {"g": 1.0, "a": 3.0}, {"g": 2.0, "a": None}]
    pts = plot_study(rows, "g", "a", tmp_path / "s.png")
    assert pts == [(1.0, 3.0), (3.0, 1.0)] and (tmp_path / "s.png").stat().st_size > 1000
    with pytest.raises(ValueError):
        plot_study([{"g": 1.0, "a": None}], "g", "a", tmp_path / "t.png")


def test_frames_of_a_leaflet_run_carry_its_crossing_counts(server, plate_result, channel_result,
                                                          tmp_path):
    # The default leaflet at the leaflet test's resolution (fluid 1 mm, leaflet 0.25 mm) for
    # 0.02 s: each frame says how many fluid particles crossed it (none) and how many the
    # no-penetration guard put back (a count that only grows); runs without an elastic body
    # in a fluid carry neither.
    c = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    bodies = c.defaults()["bodies"]
    bodies[0]["dx"] = 2.5e-4
    job = c.submit({"resolution": {"dx": 1e-3}, "bodies": bodies,
                    "time": {"end": 0.02, "output_interval": 0.01}})
    assert c.wait(job["id"], timeout=300, progress=False)["status"] == "succeeded"
    path = c.download(job["id"], tmp_path / "leaflet.h5")
    with Result(path) as r:
        frames = [r.frame(k) for k in range(r.frame_count())]
    assert len(frames) == 3
    assert [f["leaflet_crossings"] for f in frames] == [0, 0, 0]
    put_back = [f["leaflet_put_back"] for f in frames]
    assert put_back[0] == 0 and put_back == sorted(put_back)
    for other in (plate_result, channel_result):
        with Result(other) as r:
            assert "leaflet_crossings" not in r.frame(0)
            assert "leaflet_put_back" not in r.frame(r.frame_count() - 1)
