"""A job's life over real HTTP: submit, watch the event stream to the end, fetch frames and
the result, poll with ETags, idempotent retries, paging, cancel and delete."""
import json
import time
import uuid

from e2e_support import assert_problem, read_sse, tiny_scene, wait_until

LONG_END = 4.0  # simulated seconds: long enough to be caught running


def test_submit_watch_fetch_download_delete(server, client, openapi):
    r = client.post("/v1/jobs", {"scene": tiny_scene(), "tags": ["e2e", "basic"],
                                 "priority": 3})
    assert r.status == 201, r
    openapi.check("POST", "/v1/jobs", r)
    job = r.json()
    assert r.header("location") == f"/v1/jobs/{job['id']}"
    assert job["status"] in ("queued", "running")
    assert job["tags"] == ["e2e", "basic"] and job["priority"] == 3

    events, _ = read_sse(server.port, f"/v1/jobs/{job['id']}/events", timeout=120)
    kinds = [e["event"] for e in events]
    assert kinds[0] == "status" and events[0]["data"]["status"] == "queued"
    assert "progress" in kinds and "snapshot" in kinds, kinds
    assert events[-1]["event"] == "status", kinds
    assert events[-1]["data"]["status"] == "succeeded", events[-1]
    ids = [int(e["id"]) for e in events]
    assert ids == sorted(ids) and len(set(ids)) == len(ids)
    for e in events:
        schema = {"progress": "ProgressEvent", "snapshot": "SnapshotEvent",
                  "status": "StatusEvent"}[e["event"]]
        openapi_schema_check(openapi, schema, e["data"])
    snapshot_events = [e["data"] for e in events if e["event"] == "snapshot"]

    r = client.get(f"/v1/jobs/{job['id']}")
    openapi.check("GET", "/v1/jobs/{id}", r)
    done = r.json()
    assert done["status"] == "succeeded" and done["progress"] == 1.0
    assert done["started_at"] and done["finished_at"] and done["error"] is None

    r = client.get(f"/v1/jobs/{job['id']}/scene")
    openapi.check("GET", "/v1/jobs/{id}/scene", r)
    assert r.json()["time"]["end"] == 0.045 and r.json()["fluid"]["density"] == 1000.0

    r = client.get(f"/v1/jobs/{job['id']}/snapshots")
    openapi.check("GET", "/v1/jobs/{id}/snapshots", r)
    frames = r.json()["frames"]
    assert [f["index"] for f in frames] == list(range(len(frames)))
    assert len(frames) == 3  # t = 0, 0.0225, 0.045
    assert [f["index"] for f in frames] == [s["frame"] for s in snapshot_events]

    r = client.get(f"/v1/jobs/{job['id']}/snapshots/1")
    openapi.check("GET", "/v1/jobs/{id}/snapshots/{frame}", r)
    frame = r.json()
    assert frame["frame"] == 1 and abs(frame["time"] - frames[1]["time"]) < 1e-12
    n = frame["count"]
    assert n > 0
    for field in ("position", "velocity", "pressure", "density", "kind", "id"):
        assert len(frame[field]) == n, field
    assert "stress" not in frame

    r = client.get(f"/v1/jobs/{job['id']}/snapshots/1?fields=position,kind&stride=3")
    light = r.json()
    assert set(light) >= {"position", "kind"} and "velocity" not in light and "id" not in light
    keep = [i for i in frame["id"] if i % 3 == 0]
    assert light["count"] == len(keep)
    r2 = client.get(f"/v1/jobs/{job['id']}/snapshots/2?fields=id&stride=3").json()
    assert r2["id"] == sorted(r2["id"]) or set(r2["id"]) == set(keep), "stride keeps ids"
    assert all(i % 3 == 0 for i in r2["id"])

    assert_problem(client.get(f"/v1/jobs/{job['id']}/snapshots/99"), 404)
    assert_problem(client.get(f"/v1/jobs/{job['id']}/snapshots/x"), 400, parameter="frame")
    assert_problem(client.get(f"/v1/jobs/{job['id']}/snapshots/0?fields=color"), 400,
                   parameter="fields")
    assert_problem(client.get(f"/v1/jobs/{job['id']}/snapshots/0?stride=0"), 400,
                   parameter="stride")

    # The HDF5 file: whole, ranges, If-Range, 416.
    r = client.get(f"/v1/jobs/{job['id']}/result")
    assert r.status == 200
    openapi.check("GET", "/v1/jobs/{id}/result", r)
    data = r.body
    assert data[:8] == b"\x89HDF\r\n\x1a\n"
    assert r.header("accept-ranges") == "bytes"
    assert f'filename="{job["id"]}.h5"' in r.header("content-disposition")
    etag = r.header("etag")
    size = len(data)
    r = client.get(f"/v1/jobs/{job['id']}/result", headers={"Range": "bytes=100-199"})
    assert r.status == 206 and r.body == data[100:200]
    assert r.header("content-range") == f"bytes 100-199/{size}"
    r = client.get(f"/v1/jobs/{job['id']}/result", headers={"Range": "bytes=-16"})
    assert r.status == 206 and r.body == data[-16:]
    r = client.get(f"/v1/jobs/{job['id']}/result",
                   headers={"Range": "bytes=0-9", "If-Range": etag})
    assert r.status == 206 and r.body == data[:10]
    r = client.get(f"/v1/jobs/{job['id']}/result",
                   headers={"Range": "bytes=0-9", "If-Range": '"stale"'})
    assert r.status == 200 and r.body == data
    r = client.get(f"/v1/jobs/{job['id']}/result", headers={"Range": f"bytes={size}-"})
    assert_problem(r, 416)
    assert r.header("content-range") == f"bytes */{size}"
    openapi.check("GET", "/v1/jobs/{id}/result", r)
    r = client.request("HEAD", f"/v1/jobs/{job['id']}/result")
    assert r.status == 200 and int(r.header("content-length")) == size and not r.body

    r = client.get(f"/v1/jobs/{job['id']}/result.xmf")
    assert r.status == 200
    assert f"{job['id']}.h5" in r.body.decode(), "the sidecar names the file the result route gives"
    assert f'filename="{job["id"]}.xmf"' in r.header("content-disposition")

    # A late subscriber replays everything; Last-Event-ID replays only what came after.
    again, _ = read_sse(server.port, f"/v1/jobs/{job['id']}/events", timeout=30)
    assert [e["id"] for e in again] == [e["id"] for e in events]
    after, _ = read_sse(server.port, f"/v1/jobs/{job['id']}/events",
                        headers={"Last-Event-ID": events[2]["id"]}, timeout=30)
    assert [e["id"] for e in after] == [e["id"] for e in events[3:]]

    assert_problem(client.post(f"/v1/jobs/{job['id']}/cancel"), 409)
    r = client.delete(f"/v1/jobs/{job['id']}")
    assert r.status == 204
    assert_problem(client.get(f"/v1/jobs/{job['id']}"), 404)
    assert not (server.data_dir / "jobs" / job["id"]).exists()


def openapi_schema_check(openapi, name, value):
    import jsonschema
    schema = {"$ref": f"#/components/schemas/{name}"}
    jsonschema.Draft202012Validator(schema, resolver=openapi.resolver).validate(value)


def test_etag_polling_gets_304(client):
    job = client.submit()
    r = client.get(f"/v1/jobs/{job['id']}")
    etag = r.header("etag")
    assert etag
    r2 = client.get(f"/v1/jobs/{job['id']}", headers={"If-None-Match": etag})
    assert r2.status in (200, 304)
    client.wait_for(job["id"])
    final = client.get(f"/v1/jobs/{job['id']}")
    r3 = client.get(f"/v1/jobs/{job['id']}", headers={"If-None-Match": final.header("etag")})
    assert r3.status == 304 and not r3.body
    assert r3.header("etag") == final.header("etag")


def test_idempotent_retry_returns_the_same_job(client, openapi):
    key = str(uuid.uuid4())
    body = {"scene": tiny_scene(), "tags": ["idem"]}
    a = client.post("/v1/jobs", body, headers={"Idempotency-Key": key})
    b = client.post("/v1/jobs", body, headers={"Idempotency-Key": key})
    assert a.status == 201 and b.status == 201
    assert a.json()["id"] == b.json()["id"]
    assert b.header("idempotent-replayed") == "true"
    other = dict(body, priority=9)
    r = client.post("/v1/jobs", other, headers={"Idempotency-Key": key})
    assert_problem(r, 422, parameter="Idempotency-Key")
    openapi.check("POST", "/v1/jobs", r)
    tagged = client.get("/v1/jobs?tag=idem").json()["jobs"]
    assert len(tagged) == 1


def test_list_paginates_and_filters(client, openapi):
    tag = "page-" + uuid.uuid4().hex[:8]
    ids = [client.submit(tags=[tag])["id"] for _ in range(5)]
    seen, token, pages = [], "", 0
    while True:
        r = client.get(f"/v1/jobs?tag={tag}&page_size=2" + (f"&page_token={token}" if token else ""))
        assert r.status == 200
        openapi.check("GET", "/v1/jobs", r)
        page = r.json()
        seen += [j["id"] for j in page["jobs"]]
        pages += 1
        token = page["next_page_token"]
        if not token:
            break
        assert pages < 10
    assert pages == 3
    assert seen == list(reversed(ids)), "newest first, each job once"
    for job_id in ids:
        client.wait_for(job_id)
    r = client.get(f"/v1/jobs?tag={tag}&status=succeeded&page_size=100").json()
    assert len(r["jobs"]) == 5
    assert client.get(f"/v1/jobs?tag={tag}&status=queued").json()["jobs"] == []


def test_cancel_a_running_job_stops_within_a_second(server, client, openapi):
    job = client.submit(tiny_scene(end=LONG_END))
    wait_until(lambda: client.get(f"/v1/jobs/{job['id']}").json()["step"] > 0, 60,
               what="the job to be stepping")
    assert_problem(client.delete(f"/v1/jobs/{job['id']}"), 409)
    t0 = time.monotonic()
    r = client.post(f"/v1/jobs/{job['id']}/cancel")
    assert r.status == 200
    openapi.check("POST", "/v1/jobs/{id}/cancel", r)
    final = client.wait_for(job["id"], timeout=10)
    took = time.monotonic() - t0
    print(f"cancelled after {took:.3f} s")
    assert final["status"] == "cancelled"
    assert took < 1.5
    events, _ = read_sse(server.port, f"/v1/jobs/{job['id']}/events", timeout=10)
    assert events[-1]["data"]["status"] == "cancelled"
    assert client.delete(f"/v1/jobs/{job['id']}").status == 204


def test_cancel_a_queued_job(server, client):
    # Fill both workers, then queue one more at the lowest priority.
    blockers = [client.submit(tiny_scene(end=LONG_END), priority=1000) for _ in range(2)]
    job = client.submit(tiny_scene(), priority=-1000)
    assert client.get(f"/v1/jobs/{job['id']}").json()["status"] == "queued"
    r = client.post(f"/v1/jobs/{job['id']}/cancel")
    assert r.status == 200 and r.json()["status"] == "cancelled"
    assert r.json()["started_at"] is None
    assert_problem(client.get(f"/v1/jobs/{job['id']}/result"), 404)
    for b in blockers:
        client.post(f"/v1/jobs/{b['id']}/cancel")
    for b in blockers:
        assert client.wait_for(b["id"], timeout=10)["status"] == "cancelled"


def test_priority_orders_the_queue(client):
    blockers = [client.submit(tiny_scene(end=LONG_END), priority=1000) for _ in range(2)]
    wait_until(lambda: all(client.get(f"/v1/jobs/{b['id']}").json()["status"] == "running"
                           for b in blockers), 30, what="both workers busy")
    low = client.submit(tiny_scene(), priority=-5)
    mid = client.submit(tiny_scene(), priority=0)
    high = client.submit(tiny_scene(), priority=5)
    for b in blockers:
        client.post(f"/v1/jobs/{b['id']}/cancel")
    done = {j["id"]: client.wait_for(j["id"]) for j in (low, mid, high)}
    starts = [done[j["id"]]["started_at"] for j in (high, mid, low)]
    assert starts == sorted(starts), starts
    for b in blockers:
        client.wait_for(b["id"])


def test_result_of_a_running_job_is_a_conflict(client):
    job = client.submit(tiny_scene(end=LONG_END))
    wait_until(lambda: client.get(f"/v1/jobs/{job['id']}").json()["status"] == "running", 30,
               what="running")
    assert_problem(client.get(f"/v1/jobs/{job['id']}/result"), 409)
    # Frames are served while it runs.
    wait_until(lambda: client.get(f"/v1/jobs/{job['id']}/snapshots").json()["frames"], 60,
               what="a first frame")
    r = client.get(f"/v1/jobs/{job['id']}/snapshots/0?fields=position")
    assert r.status == 200 and r.json()["count"] > 0
    client.post(f"/v1/jobs/{job['id']}/cancel")
    client.wait_for(job["id"])


def test_wall_time_limit_fails_the_job_with_that_reason(client, openapi):
    job = client.submit(tiny_scene(end=LONG_END * 10), limits={"wall_time_s": 1})
    final = client.wait_for(job["id"], timeout=30)
    assert final["status"] == "failed", final
    assert final["error"]["type"].endswith(":wall-time-exceeded"), final["error"]
    assert "wall-time" in final["error"]["detail"]


def test_event_stream_sends_heartbeats_while_idle(server, client):
    blockers = [client.submit(tiny_scene(end=LONG_END), priority=1000) for _ in range(2)]
    job = client.submit(tiny_scene(), priority=-1000)
    t0 = time.monotonic()
    events, comments = read_sse(server.port, f"/v1/jobs/{job['id']}/events", timeout=3)
    assert time.monotonic() - t0 >= 2.5
    assert any("heartbeat" in c for c in comments), comments
    assert events and events[0]["data"]["status"] == "queued"
    for b in blockers + [job]:
        client.post(f"/v1/jobs/{b['id']}/cancel")
    for b in blockers:
        client.wait_for(b["id"])


def test_event_stream_as_ndjson(server, client):
    import http.client
    job = client.submit()
    client.wait_for(job["id"])
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=30)
    conn.request("GET", f"/v1/jobs/{job['id']}/events",
                 headers={"Accept": "application/x-ndjson"})
    r = conn.getresponse()
    assert r.status == 200
    assert r.getheader("Content-Type").startswith("application/x-ndjson")
    lines = [json.loads(line) for line in r.read().decode().splitlines() if line]
    conn.close()
    assert lines[0]["event"] == "status" and lines[0]["data"]["status"] == "queued"
    assert lines[-1]["event"] == "status" and lines[-1]["data"]["status"] == "succeeded"
    assert any(line["event"] == "snapshot" for line in lines)
