"""Parameter studies over real HTTP: a grid of fluid-only variants, validation of every
variant before anything is queued, idempotent creation, summary numbers of elastic bodies
(checked against the result files), the CSV table, cancel and delete."""
import csv
import io
import json
import math
import uuid

import h5py
import numpy as np

from e2e_support import assert_problem, tiny_scene, wait_until

SWEPT_VISCOSITY = "/fluid/viscosity"
SWEPT_FORCE = "/body_force/amplitude/0"


def plate(shear_modulus, end=0.15, dx=0.005, gravity=2.0):
    """A solid-only cantilever bending under a body force (no fluid: runs of elastic bodies in
    a fluid still stop with a density-drift diagnosis after ~0.03 s, issue 3)."""
    clamp = 4 * dx
    sym = {"type": "symmetry"}
    return {
        "fluid": None,
        "domain": {"length": 0.3, "height": 0.2, "left": sym, "right": sym, "bottom": sym,
                   "top": sym},
        "bodies": [{
            "name": "plate", "kind": "elastic",
            "shape": {"type": "rectangle", "min": [0.0, 0.09], "max": [clamp + 0.2, 0.11]},
            "clamp": {"type": "rectangle", "min": [0.0, 0.09 - dx], "max": [clamp, 0.11 + dx]},
            "material": {"density": 1000.0, "shear_modulus": shear_modulus,
                         "poisson_ratio": 0.3975, "artificial_stress": 0.3},
        }],
        "body_force": {"mean": [0.0, -gravity], "amplitude": [0.0, 0.0],
                       "waveform": "constant"},
        "resolution": {"dx": dx},
        "time": {"end": end, "output_interval": 0.01},
    }


def all_job_ids(client):
    ids, token = [], ""
    for _ in range(1000):
        page = client.get("/v1/jobs?page_size=100" + (f"&page_token={token}" if token else ""))
        ids += [j["id"] for j in page.json()["jobs"]]
        token = page.json()["next_page_token"]
        if not token:
            return ids
    raise AssertionError("paging did not end")


def wait_study(client, sid, timeout=240):
    return wait_until(lambda: (lambda s: s if s["status"] == "finished" else None)(
        client.get(f"/v1/studies/{sid}").json()), timeout, interval=0.2, what=f"study {sid}")


def peak_drop(client, job_id):
    """max |p1 - p2| over the samples of the first two point probes, from the result file
    (None when the scene has fewer than two point probes or they never saw fluid)."""
    scene = client.get(f"/v1/jobs/{job_id}/scene").json()
    points = [p["name"] for p in scene.get("probes", []) if p.get("type") == "point"]
    if len(points) < 2:
        return None
    with h5py.File(io.BytesIO(client.get(f"/v1/jobs/{job_id}/result").body), "r") as f:
        d = np.abs(f[f"probes/{points[0]}/pressure"][()] - f[f"probes/{points[1]}/pressure"][()])
    d = d[np.isfinite(d)]
    return float(d.max()) if d.size else None


def test_sweep_runs_every_combination(server, client, openapi):
    body = {"base": tiny_scene(),
            "sweep": {SWEPT_VISCOSITY: [0.001, 0.002], SWEPT_FORCE: [0.0001, 0.0002, 0.0004]},
            "tags": ["grid"], "priority": 2}
    r = client.post("/v1/studies", body)
    assert r.status == 201, r
    openapi.check("POST", "/v1/studies", r)
    study = r.json()
    sid = study["id"]
    assert r.header("location") == f"/v1/studies/{sid}"
    assert study["parameters"] == [SWEPT_FORCE, SWEPT_VISCOSITY]  # JSON object order (sorted)
    assert study["variants"] == 6 and len(study["jobs"]) == 6
    # Row-major: the first parameter varies slowest.
    expect = [{SWEPT_FORCE: f, SWEPT_VISCOSITY: v}
              for f in (0.0001, 0.0002, 0.0004) for v in (0.001, 0.002)]
    assert [j["values"] for j in study["jobs"]] == expect
    assert [j["position"] for j in study["jobs"]] == list(range(6))

    # Ordinary jobs, tagged with the study, each running its own values.
    tagged = client.get(f"/v1/jobs?tag=study:{sid}&page_size=100").json()["jobs"]
    assert sorted(j["id"] for j in tagged) == sorted(j["id"] for j in study["jobs"])
    for j in tagged:
        assert j["tags"] == ["grid", f"study:{sid}"] and j["priority"] == 2
    for j in study["jobs"]:
        scene = client.get(f"/v1/jobs/{j['id']}/scene").json()
        assert scene["fluid"]["viscosity"] == j["values"][SWEPT_VISCOSITY]
        assert scene["body_force"]["amplitude"][0] == j["values"][SWEPT_FORCE]
        assert scene["body_force"]["amplitude"][1] == 0.0  # the rest of the array is kept
        assert scene["domain"]["left"]["type"] == "periodic"  # the base is kept

    done = wait_study(client, sid)
    r = client.get(f"/v1/studies/{sid}")
    openapi.check("GET", "/v1/studies/{id}", r)
    assert done["counts"]["succeeded"] == 6, done["counts"]
    for j in done["jobs"]:
        s = j["summary"]
        assert s["bodies"] == {}
        assert s["wall_s"] > 0 and s["wall_s"] == j["wall_s"]
        assert s["peak_pressure_drop"] == peak_drop(client, j["id"])

    r = client.get(f"/v1/studies/{sid}/table.csv")
    openapi.check("GET", "/v1/studies/{id}/table.csv", r)
    assert r.header("content-type").startswith("text/csv")
    rows = list(csv.DictReader(io.StringIO(r.body.decode())))
    assert list(rows[0]) == ["id", "status", SWEPT_FORCE, SWEPT_VISCOSITY, "wall_s",
                             "peak_pressure_drop"]
    assert [row["id"] for row in rows] == [j["id"] for j in done["jobs"]]
    for row, j in zip(rows, done["jobs"]):
        assert row["status"] == "succeeded"
        assert float(row[SWEPT_VISCOSITY]) == j["values"][SWEPT_VISCOSITY]
        drop = j["summary"]["peak_pressure_drop"]
        assert float(row["wall_s"]) == j["wall_s"]
        assert (row["peak_pressure_drop"] == "") if drop is None \
            else float(row["peak_pressure_drop"]) == drop


def test_every_variant_is_validated_before_any_job_is_queued(client, openapi):
    before = set(all_job_ids(client))
    # The second variant's viscosity breaks the scene's rules: nothing may be queued.
    r = client.post("/v1/studies", {"base": tiny_scene(), "variants": [
        {SWEPT_VISCOSITY: 0.002}, {SWEPT_VISCOSITY: -1.0}, {SWEPT_VISCOSITY: 0.003}]})
    p = assert_problem(r, 422, pointer="/variants/1/~1fluid~1viscosity")
    openapi.check("POST", "/v1/studies", r)
    assert p["variant"] == 1 and p["values"] == {SWEPT_VISCOSITY: -1.0}
    assert "Variant 1" in p["detail"] and "Nothing was queued" in p["detail"]

    r = client.post("/v1/studies", {"base": tiny_scene(),
                                    "sweep": {SWEPT_VISCOSITY: [0.001, 0.002, "thick"]}})
    assert_problem(r, 422, pointer="/sweep/~1fluid~1viscosity/2")
    # A problem outside the swept members points into the base.
    base = tiny_scene()
    base["time"]["end"] = -1.0
    r = client.post("/v1/studies", {"base": base, "sweep": {SWEPT_VISCOSITY: [0.001]}})
    assert_problem(r, 422, pointer="/base/time/end")
    # A variant over the memory cap is refused like a job would be.
    r = client.post("/v1/studies", {"base": tiny_scene(),
                                    "sweep": {"/resolution/dx": [2.5e-5, 1e-6]}})
    p = assert_problem(r, 422, pointer="/sweep/~1resolution~1dx/1")
    assert p["type"].endswith("memory-limit") and p["variant"] == 1
    # The request's own shape.
    assert_problem(client.post("/v1/studies", {"sweep": {SWEPT_VISCOSITY: [1e-3]}}), 422,
                   pointer="/base")
    assert_problem(client.post("/v1/studies", {"base": {}}), 422, pointer="/sweep")
    assert_problem(client.post("/v1/studies", {"base": {}, "sweep": {SWEPT_VISCOSITY: [1e-3]},
                                               "variants": [{SWEPT_VISCOSITY: 1e-3}]}), 422,
                   pointer="/variants")
    assert_problem(client.post("/v1/studies", {"base": {}, "sweep": {"fluid": [1]}}), 422,
                   pointer="/sweep/fluid")
    assert_problem(client.post("/v1/studies", {"base": {}, "sweep": {"/fluid/viscosty": [1]}}),
                   422, pointer="/sweep/~1fluid~1viscosty/0")
    assert_problem(client.post("/v1/studies", {"base": {}, "sweep": {SWEPT_VISCOSITY: []}}),
                   422, pointer="/sweep/~1fluid~1viscosity")
    big = {f"/bodies/0/material/{k}": [1, 2, 3, 4, 5, 6, 7]
           for k in ("shear_modulus", "density", "poisson_ratio")}
    assert_problem(client.post("/v1/studies", {"base": {}, "sweep": big}), 422,
                   pointer="/sweep")
    assert_problem(client.post("/v1/studies", {"base": {}, "sweep": {SWEPT_VISCOSITY: [1]},
                                               "color": "red"}), 422, pointer="/color")
    assert_problem(client.post("/v1/studies", "{not json"), 400)
    # A solid-only base has no /fluid to sweep.
    assert_problem(client.post("/v1/studies", {"base": plate(7e5),
                                               "sweep": {SWEPT_VISCOSITY: [1e-3]}}), 422,
                   pointer="/sweep/~1fluid~1viscosity/0")
    assert set(all_job_ids(client)) == before, "a refused study queued jobs"


def test_creation_is_idempotent(client):
    key = "study-" + uuid.uuid4().hex
    body = {"base": tiny_scene(), "sweep": {SWEPT_VISCOSITY: [0.001, 0.002]}}
    first = client.post("/v1/studies", body, headers={"Idempotency-Key": key})
    assert first.status == 201 and first.header("idempotent-replayed") is None
    count = len(all_job_ids(client))
    again = client.post("/v1/studies", body, headers={"Idempotency-Key": key})
    assert again.status == 201 and again.header("idempotent-replayed") == "true"
    assert again.json()["id"] == first.json()["id"]
    assert [j["id"] for j in again.json()["jobs"]] == [j["id"] for j in first.json()["jobs"]]
    assert len(all_job_ids(client)) == count, "a replayed creation queued jobs"
    other = dict(body, sweep={SWEPT_VISCOSITY: [0.003]})
    assert_problem(client.post("/v1/studies", other, headers={"Idempotency-Key": key}), 422,
                   parameter="Idempotency-Key")
    wait_study(client, first.json()["id"])


def tip_numbers(h5_path):
    """The plate's summary numbers recomputed here from the result file with h5py: the
    particle farthest from the clamp at frame 0 followed by id; the chord from the centroid
    of the particles inside the clamp."""
    with h5py.File(h5_path, "r") as f:
        kinds = json.loads(f.attrs["kinds"])
        scene = json.loads(f["scene"][()].decode())
        clamp = scene["bodies"][0]["clamp"]
        names = sorted(f["snapshots"])[:int(f["snapshots"].attrs["frames_complete"])]
        g0 = f["snapshots"][names[0]]
        el = g0["kind"][()] == kinds["elastic"]
        x0, ids0 = g0["position"][()][el], g0["id"][()][el]
        (cx0, cy0), (cx1, cy1) = clamp["min"], clamp["max"]
        inside = (x0[:, 0] >= cx0) & (x0[:, 0] <= cx1) & (x0[:, 1] >= cy0) & (x0[:, 1] <= cy1)
        anchor = x0[inside].mean(axis=0)
        dist = np.hypot(np.maximum(0, np.maximum(cx0 - x0[:, 0], x0[:, 0] - cx1)),
                        np.maximum(0, np.maximum(cy0 - x0[:, 1], x0[:, 1] - cy1)))
        tip_id = ids0[np.argmax(dist)]
        tips = []
        for n in names:
            g = f["snapshots"][n]
            tips.append(g["position"][()][g["id"][()] == tip_id][0])
        if "bodies/plate/tip" in f:  # written by the solver once it stores the tip itself
            tips = list(f["bodies/plate/tip"][()])
    tips = np.asarray(tips)
    disp = np.linalg.norm(tips - tips[0], axis=1).max()
    c0, c = tips[0] - anchor, tips - anchor
    turn = np.arctan2(c0[0] * c[:, 1] - c0[1] * c[:, 0], c @ c0)
    return disp, np.degrees(np.abs(turn)).max()


def test_elastic_body_summary_numbers(client, openapi, tmp_path):
    g_values = [3.0e5, 1.2e6]
    r = client.post("/v1/studies", {"base": plate(7e5),
                                    "sweep": {"/bodies/0/material/shear_modulus": g_values}})
    assert r.status == 201, r
    sid = r.json()["id"]
    done = wait_study(client, sid)
    openapi.check("GET", "/v1/studies/{id}", client.get(f"/v1/studies/{sid}"))
    assert done["counts"]["succeeded"] == 2, done
    numbers = []
    for j in done["jobs"]:
        b = j["summary"]["bodies"]["plate"]
        assert b["kind"] == "elastic"
        data = client.get(f"/v1/jobs/{j['id']}/result").body
        path = tmp_path / f"{j['id']}.h5"
        path.write_bytes(data)
        disp, angle = tip_numbers(path)
        print(f"G = {j['values']['/bodies/0/material/shear_modulus']:.3g} Pa: max tip "
              f"displacement {b['max_tip_displacement']:.4g} m (here {disp:.4g}), max opening "
              f"{b['max_opening_angle_deg']:.4g} deg (here {angle:.4g})")
        assert math.isclose(b["max_tip_displacement"], disp, rel_tol=1e-9)
        assert math.isclose(b["max_opening_angle_deg"], angle, rel_tol=1e-9)
        # Solid only: the fluid's force on the plate is zero wherever the file records it.
        assert b["peak_force"] in (None, 0.0)
        numbers.append((b["max_tip_displacement"], b["max_opening_angle_deg"]))
    # The plate bends: a sag of millimetres, and the stiffer plate (4x G) bends less.
    assert numbers[0][0] > 1e-3 and numbers[0][1] > 0.1
    assert numbers[1][0] < numbers[0][0] and numbers[1][1] < numbers[0][1]

    rows = list(csv.DictReader(io.StringIO(client.get(f"/v1/studies/{sid}/table.csv")
                                           .body.decode())))
    for row, (disp, angle) in zip(rows, numbers):
        assert float(row["plate.max_tip_displacement"]) == disp
        assert float(row["plate.max_opening_angle_deg"]) == angle


def test_cancel_then_delete(client, openapi):
    body = {"base": tiny_scene(end=50.0, output_interval=1.0),
            "sweep": {SWEPT_VISCOSITY: [0.001, 0.0011, 0.0012, 0.0013]}}
    study = client.post("/v1/studies", body).json()
    sid = study["id"]
    r = client.delete(f"/v1/studies/{sid}")
    p = assert_problem(r, 409)
    openapi.check("DELETE", "/v1/studies/{id}", r)
    assert p["unfinished_jobs"] == 4 and f"/v1/studies/{sid}/cancel" in p["detail"]

    r = client.post(f"/v1/studies/{sid}/cancel")
    assert r.status == 200, r
    openapi.check("POST", "/v1/studies/{id}/cancel", r)
    done = wait_study(client, sid, timeout=60)
    assert done["counts"]["cancelled"] == 4, done["counts"]

    r = client.delete(f"/v1/studies/{sid}")
    assert r.status == 204, r
    openapi.check("DELETE", "/v1/studies/{id}", r)
    assert_problem(client.get(f"/v1/studies/{sid}"), 404)
    assert_problem(client.get(f"/v1/studies/{sid}/table.csv"), 404)
    for j in study["jobs"]:
        assert_problem(client.get(f"/v1/jobs/{j['id']}"), 404)
    assert_problem(client.post(f"/v1/studies/{sid}/cancel"), 404)
    assert_problem(client.delete(f"/v1/studies/{sid}"), 404)


def test_a_job_deleted_on_its_own_shows_as_deleted(client):
    study = client.post("/v1/studies", {"base": tiny_scene(),
                                        "variants": [{SWEPT_VISCOSITY: 0.001}]}).json()
    sid, jid = study["id"], study["jobs"][0]["id"]
    wait_study(client, sid)
    assert client.delete(f"/v1/jobs/{jid}").status == 204
    s = client.get(f"/v1/studies/{sid}").json()
    assert s["jobs"][0]["status"] == "deleted" and s["counts"]["deleted"] == 1
    assert s["status"] == "finished"
    assert client.delete(f"/v1/studies/{sid}").status == 204
