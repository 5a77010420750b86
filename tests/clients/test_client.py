"""The Python client against a real server on a loopback port: the job API, frames as numpy
arrays, downloads, and every error path (server down, problem+json errors, an event stream
and a download broken part-way and resumed)."""
import hashlib
import time
import uuid

import h5py
import numpy as np
import pytest

from client_support import CuttingProxy, free_port, header, tiny_scene

import mitralsph
from mitralsph import ApiError, JobTimeout, ServerUnreachable, StreamBroken


def direct_result(server, job_id):
    import http.client
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=30)
    conn.request("GET", f"/v1/jobs/{job_id}/result")
    r = conn.getresponse()
    body = r.read()
    conn.close()
    assert r.status == 200
    return body


def test_submit_wait_list_frame_download(api, server, tmp_path):
    tag = "client-" + uuid.uuid4().hex[:8]
    ids = [api.submit(tiny_scene(), tags=[tag], priority=2)["id"] for _ in range(3)]
    job = api.wait(ids[0], timeout=120, progress=False)
    assert job["status"] == "succeeded" and job["progress"] == 1.0
    assert job["tags"] == [tag] and job["priority"] == 2
    for i in ids[1:]:
        assert api.wait(i, timeout=120, progress=False)["status"] == "succeeded"

    # list() follows the page tokens: one job per page, all three come back, newest first.
    listed = [j["id"] for j in api.list(tag=tag, page_size=1)]
    assert listed == ids[::-1]
    assert [j["id"] for j in api.list(tag=tag, status="succeeded")] == ids[::-1]
    assert list(api.list(tag=tag, status="failed")) == []

    frames = api.snapshots(ids[0])
    assert len(frames) == 3
    f = api.frame(ids[0], 1)
    n = f["count"]
    assert n > 0 and f["frame"] == 1 and abs(f["time"] - frames[1]["time"]) < 1e-12
    assert f["position"].shape == (n, 2) and f["position"].dtype == np.float64
    assert f["velocity"].shape == (n, 2)
    assert f["pressure"].shape == (n,) and f["kind"].dtype == np.int32
    assert f["id"].dtype == np.int64
    light = api.frame(ids[0], 1, fields=["position", "kind"], stride=3)
    assert "velocity" not in light and light["position"].shape == (light["count"], 2)
    assert light["count"] == int(np.sum(f["id"] % 3 == 0))

    out = tmp_path / "r.h5"
    assert api.download(ids[0], out) == str(out)
    assert out.read_bytes() == direct_result(server, ids[0])
    assert not (tmp_path / "r.h5.part").exists()
    with h5py.File(out, "r") as h5:
        x = h5["snapshots/000001/position"][()]
    order = np.argsort(f["id"])
    with h5py.File(out, "r") as h5:
        ids1 = h5["snapshots/000001/id"][()]
    assert np.array_equal(x[np.argsort(ids1)], f["position"][order])

    done = api.get(ids[0])
    assert done["id"] == ids[0] and api.scene(ids[0])["time"]["end"] == 0.045
    api.delete(ids[2])
    with pytest.raises(ApiError) as e:
        api.get(ids[2])
    assert e.value.status == 404


def test_server_down_is_server_unreachable():
    port = free_port()  # nothing listens there
    c = mitralsph.Client(f"http://127.0.0.1:{port}", retries=1, retry_delay=0.01)
    with pytest.raises(ServerUnreachable) as e:
        c.get("0123456789abcdef")
    assert f"127.0.0.1:{port}" in str(e.value)
    with pytest.raises(ServerUnreachable):
        c.submit({})
    # Streams and downloads retry, then give up with the reason.
    with pytest.raises(StreamBroken):
        list(c.events("0123456789abcdef"))
    with pytest.raises(StreamBroken):
        c.download("0123456789abcdef", "/tmp/never-written-" + uuid.uuid4().hex)
    assert isinstance(ServerUnreachable("x"), ConnectionError)


def test_4xx_errors_carry_the_problem(api):
    with pytest.raises(ApiError) as e:
        api.submit({"fluid": {"viscosity": -1.0}, "time": {"end": "soon"}})
    err = e.value
    assert err.status == 422
    assert err.type == "urn:mitralsph:problem:invalid-scene"
    assert err.title == "Invalid scene" and "problem" in err.detail
    pointers = {x.get("pointer") for x in err.errors}
    assert {"/scene/fluid/viscosity", "/scene/time/end"} <= pointers, err.errors
    assert err.problem["status"] == 422 and err.instance == "/v1/jobs"
    assert "/scene/fluid/viscosity" in str(err)  # the message names the field

    with pytest.raises(ApiError) as e:
        api.get("0000000000000000")
    assert e.value.status == 404 and e.value.type == "urn:mitralsph:problem:not-found"
    assert "0000000000000000" in e.value.detail

    with pytest.raises(ApiError) as e:
        list(api.list(status="sleeping"))
    assert e.value.status == 400
    assert [x.get("parameter") for x in e.value.errors] == ["status"]

    with pytest.raises(ApiError) as e:
        api.frame("0000000000000000", 0)
    assert e.value.status == 404

    key = "k-" + uuid.uuid4().hex
    first = api.submit(tiny_scene(), idempotency_key=key)
    again = api.submit(tiny_scene(), idempotency_key=key)
    assert again["id"] == first["id"]
    with pytest.raises(ApiError) as e:
        api.submit(tiny_scene(end=0.0225), idempotency_key=key)
    assert e.value.status == 422 and e.value.type.endswith("idempotency-key-reused")
    api.wait(first["id"], timeout=120, progress=False)
    with pytest.raises(ApiError) as e:
        api.cancel(first["id"])
    assert e.value.status == 409 and e.value.problem["job_status"] == "succeeded"
    with pytest.raises(ApiError) as e:
        list(api.events("0000000000000000"))
    assert e.value.status == 404


def read_all_events(server, job_id):
    """The stored stream read straight from the server, without the proxy."""
    c = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    return [(e.id, e.type, e.data) for e in c.events(job_id, timeout=120)]


def test_broken_event_stream_resumes_with_last_event_id(server):
    # A job long enough to stream progress while the proxy cuts the stream twice.
    scene = tiny_scene(end=0.45, output_interval=0.0225)
    direct = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    job = direct.submit(scene)
    with CuttingProxy(server.port, cut_after=700, cuts=2) as proxy:
        c = mitralsph.Client(proxy.url, retry_delay=0.05)
        got = [(e.id, e.type, e.data) for e in c.events(job["id"], timeout=180)]
        assert proxy.cut_done == 2
        heads = list(proxy.requests)
    assert got[-1][1] == "status" and got[-1][2]["status"] == "succeeded"
    ids = [g[0] for g in got]
    assert ids == sorted(set(ids)), "no event repeated or out of order"
    # Nothing was lost: the client saw exactly the stream the server stored.
    assert got == read_all_events(server, job["id"])
    # The first request had no Last-Event-ID; each reconnect named the last event received.
    assert len(heads) >= 3
    assert header(heads[0], "Last-Event-ID") is None
    resumed = [int(header(h, "Last-Event-ID")) for h in heads[1:3]]
    assert all(r in ids for r in resumed) and resumed[0] < resumed[1]


def test_event_stream_gives_up_after_its_retries(server):
    direct = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    job = direct.submit(tiny_scene())
    direct.wait(job["id"], timeout=120, progress=False)
    # Every connection is cut before the first byte of the answer.
    with CuttingProxy(server.port, cut_after=0, cuts=100) as proxy:
        c = mitralsph.Client(proxy.url, retries=3, retry_delay=0.01)
        with pytest.raises(StreamBroken) as e:
            list(c.events(job["id"]))
        assert proxy.cut_done == 4  # the first try and three reconnects
    assert "3 reconnects" in str(e.value)


def test_broken_download_resumes_with_range(server, tmp_path):
    direct = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    job = direct.submit(tiny_scene())
    direct.wait(job["id"], timeout=120, progress=False)
    whole = direct_result(server, job["id"])
    assert len(whole) > 3000
    with CuttingProxy(server.port, cut_after=1500, cuts=2) as proxy:
        c = mitralsph.Client(proxy.url, retry_delay=0.01)
        out = c.download(job["id"], tmp_path / "cut.h5")
        heads = list(proxy.requests)
    data = open(out, "rb").read()
    assert hashlib.sha256(data).hexdigest() == hashlib.sha256(whole).hexdigest()
    assert header(heads[0], "Range") is None
    # The answer's head takes part of the 1500 bytes, so the first resume starts at what
    # arrived of the body: more than 0, less than 1500; the second one further on.
    starts = [int(header(h, "Range").split("=")[1].rstrip("-")) for h in heads[1:3]]
    assert 0 < starts[0] < 1500 and starts[0] < starts[1] < len(whole)
    assert header(heads[1], "If-Range")


def test_download_resumes_an_earlier_interrupted_call(server, tmp_path):
    direct = mitralsph.Client(f"http://127.0.0.1:{server.port}")
    job = direct.submit(tiny_scene())
    direct.wait(job["id"], timeout=120, progress=False)
    whole = direct_result(server, job["id"])
    out = tmp_path / "later.h5"
    with CuttingProxy(server.port, cut_after=2000, cuts=100) as proxy:
        c = mitralsph.Client(proxy.url, retries=0)
        with pytest.raises(StreamBroken):
            c.download(job["id"], out)
    part = tmp_path / "later.h5.part"
    assert part.exists() and 0 < part.stat().st_size < len(whole)
    have = part.stat().st_size
    with CuttingProxy(server.port, cut_after=0, cuts=0) as proxy:
        mitralsph.Client(proxy.url).download(job["id"], out)
        heads = list(proxy.requests)
    assert out.read_bytes() == whole and not part.exists()
    assert header(heads[0], "Range") == f"bytes={have}-"


def test_wait_times_out_and_cancel_stops_the_job(api):
    job = api.submit(tiny_scene(end=50.0, output_interval=1.0))
    t0 = time.monotonic()
    with pytest.raises(JobTimeout):
        api.wait(job["id"], timeout=0.5, progress=False)
    assert time.monotonic() - t0 < 10
    api.cancel(job["id"])
    assert api.wait(job["id"], timeout=60, progress=False)["status"] == "cancelled"
