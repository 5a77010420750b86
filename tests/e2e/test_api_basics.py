"""Routes that need no run: health, metrics, scene defaults and check, and every error path
of the request layer, each against api/openapi.yaml."""
import json
import socket
import time

from e2e_support import assert_problem, tiny_scene


def test_health_and_metrics(client, openapi):
    r = client.get("/healthz")
    assert r.status == 200
    assert r.json()["status"] == "ok"
    openapi.check("GET", "/healthz", r)
    r = client.get("/metrics")
    assert r.status == 200
    text = r.body.decode()
    for name in ("mitralsph_jobs_queued", "mitralsph_jobs_running",
                 "mitralsph_particle_steps_per_second", "mitralsph_http_requests_total",
                 "mitralsph_http_request_duration_seconds_bucket"):
        assert name in text, name
    assert 'route="/healthz"' in text


def test_scene_defaults_are_the_papers_case(client, openapi):
    r = client.get("/v1/scene/defaults")
    assert r.status == 200
    openapi.check("GET", "/v1/scene/defaults", r)
    scene = r.json()
    assert scene["bodies"], "the default scene has the leaflet"


def test_scene_check_fills_in_and_estimates(client, openapi):
    r = client.post("/v1/scene/check", tiny_scene())
    assert r.status == 200, r
    openapi.check("POST", "/v1/scene/check", r)
    body = r.json()
    assert body["particles"] > 0 and body["memory_bytes"] > 0
    assert body["fits"] is True
    assert body["scene"]["fluid"]["density"] == 1000.0


def test_scene_check_lists_every_problem_with_its_pointer(client, openapi):
    r = client.post("/v1/scene/check", {"fluid": {"density": -1}, "resolution": {"dx": "x"},
                                        "bogus": 1})
    p = assert_problem(r, 422, pointer="/fluid/density")
    openapi.check("POST", "/v1/scene/check", r)
    pointers = {e["pointer"] for e in p["errors"]}
    assert {"/fluid/density", "/resolution/dx", "/bogus"} <= pointers, p


def test_submit_refuses_bad_json(client, openapi):
    r = client.post("/v1/jobs", '{"scene": {', headers={"Content-Type": "application/json"})
    p = assert_problem(r, 400)
    assert "byte" in p["detail"]
    openapi.check("POST", "/v1/jobs", r)


def test_submit_refuses_an_empty_body_and_a_form(client):
    assert_problem(client.post("/v1/jobs", b"", headers={"Content-Type": "application/json"}),
                   400)
    assert_problem(client.post("/v1/jobs", b"--x--",
                               headers={"Content-Type": "multipart/form-data; boundary=x"}), 415)


def test_submit_refuses_a_bad_envelope_with_pointers(client, openapi):
    r = client.post("/v1/jobs", {"scene": {}, "priority": "high", "tags": [1],
                                 "limits": {"wall_time_s": -1, "cpu": 3}, "extra": True})
    p = assert_problem(r, 422)
    openapi.check("POST", "/v1/jobs", r)
    pointers = {e["pointer"] for e in p["errors"]}
    assert {"/priority", "/tags/0", "/limits/wall_time_s", "/limits/cpu", "/extra"} <= pointers
    assert_problem(client.post("/v1/jobs", {"priority": 1}), 422, pointer="/scene")
    assert_problem(client.post("/v1/jobs", [1, 2]), 422)


def test_submit_refuses_a_bad_scene_before_queueing(client, openapi):
    before = client.get("/v1/jobs?page_size=100").json()["jobs"]
    r = client.post("/v1/jobs", {"scene": {"resolution": {"dx": -0.001}}})
    assert_problem(r, 422, pointer="/scene/resolution/dx")
    openapi.check("POST", "/v1/jobs", r)
    after = client.get("/v1/jobs?page_size=100").json()["jobs"]
    assert len(after) == len(before), "a refused scene must not be queued"


def test_submit_refuses_a_scene_over_the_memory_cap(client, openapi):
    # The server runs with --max-job-memory-mb 512; the default channel at a fine dx is larger.
    r = client.post("/v1/jobs", {"scene": {"bodies": [], "resolution": {"dx": 0.00002}}})
    p = assert_problem(r, 422, pointer="/scene/resolution/dx")
    assert p["type"].endswith(":memory-limit"), p
    openapi.check("POST", "/v1/jobs", r)
    # A job's own memory limit is a cap too.
    r = client.post("/v1/jobs", {"scene": tiny_scene(), "limits": {"memory_mb": 0.001}})
    assert_problem(r, 422, pointer="/scene/resolution/dx")


def test_unknown_job_routes_and_methods(client, openapi):
    for path in ("/v1/jobs/0123456789abcdef", "/v1/jobs/0123456789abcdef/snapshots",
                 "/v1/jobs/0123456789abcdef/snapshots/0", "/v1/jobs/0123456789abcdef/result",
                 "/v1/jobs/0123456789abcdef/result.xmf", "/v1/jobs/0123456789abcdef/events"):
        assert_problem(client.get(path), 404)
    r = client.get("/v1/jobs/0123456789abcdef")
    openapi.check("GET", "/v1/jobs/{id}", r)
    assert_problem(client.post("/v1/jobs/0123456789abcdef/cancel"), 404)
    assert_problem(client.delete("/v1/jobs/0123456789abcdef"), 404)
    assert_problem(client.get("/nothing/here"), 404)
    r = client.request("PUT", "/v1/jobs")
    assert_problem(r, 405)
    assert "GET" in r.header("allow") and "POST" in r.header("allow")


def test_list_refuses_bad_parameters(client, openapi):
    for query, param in (("status=done", "status"), ("page_size=0", "page_size"),
                         ("page_size=1000", "page_size"), ("page_size=x", "page_size"),
                         ("page_token=forged", "page_token")):
        r = client.get("/v1/jobs?" + query)
        assert_problem(r, 400, parameter=param)
        openapi.check("GET", "/v1/jobs", r)


def test_path_traversal_is_refused(server):
    with socket.create_connection(("127.0.0.1", server.port), timeout=10) as s:
        s.sendall(b"GET /v1/jobs/../../etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n")
        answer = s.recv(65536).decode(errors="replace")
    assert answer.startswith("HTTP/1.1 400"), answer[:200]


def test_too_large_body_is_refused_without_reading_it(server):
    # The server runs with --max-body-bytes 262144; announce 100 MB and send almost none.
    with socket.create_connection(("127.0.0.1", server.port), timeout=10) as s:
        s.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  b"Content-Length: 100000000\r\n\r\n{\"scene\":")
        t0 = time.monotonic()
        answer = s.recv(65536).decode(errors="replace")
        took = time.monotonic() - t0
    head, _, body = answer.partition("\r\n\r\n")
    assert head.startswith("HTTP/1.1 413"), head
    assert "application/problem+json" in head
    assert json.loads(body)["status"] == 413
    print(f"413 for a 100 MB announcement after {took * 1000:.1f} ms")
    assert took < 2


def test_keep_alive_serves_several_requests_on_one_connection(server):
    with socket.create_connection(("127.0.0.1", server.port), timeout=10) as s:
        f = s.makefile("rb")
        for _ in range(3):
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            status = f.readline()
            assert status.startswith(b"HTTP/1.1 200"), status
            length = 0
            while True:
                line = f.readline().strip()
                if not line:
                    break
                name, _, value = line.partition(b":")
                if name.lower() == b"content-length":
                    length = int(value)
            f.read(length)


def test_every_documented_route_exists(client, openapi):
    for template, ops in openapi.doc["paths"].items():
        path = template.replace("{id}", "0123456789abcdef").replace("{frame}", "0")
        for method in ops:
            if method not in ("get", "post", "delete"):
                continue
            body = {"scene": 1} if method == "post" else None  # refused: no job is made
            r = client.request(method.upper(), path, body=body)
            assert r.status != 405, (method, template, r)
            if r.status == 404:
                assert "No route" not in r.json()["detail"], (method, template, r)


def test_submit_refuses_a_valid_scene_the_solver_cannot_run_yet(client, openapi):
    # A compressible leaflet in the fluid is a valid scene, but the coupling runs only the
    # paper's incompressible solid (poisson_ratio 0.5): the submit is refused, nothing is queued.
    before = client.get("/v1/jobs").json()["jobs"]
    r = client.post("/v1/jobs", {"scene": {"bodies": [{"name": "leaflet", "kind": "elastic",
                                 "shape": {"type": "rectangle", "min": [0.01, 0.0],
                                           "max": [0.0105, 0.019]},
                                 "material": {"density": 1056.0, "shear_modulus": 1.2e6,
                                              "poisson_ratio": 0.45,
                                              "artificial_stress": 0.3}}]}})
    p = assert_problem(r, 422, pointer="/scene/bodies/0/material/poisson_ratio")
    openapi.check("POST", "/v1/jobs", r)
    assert any(e.get("rule") == "not_supported" for e in p["errors"]), p
    assert client.get("/v1/jobs").json()["jobs"] == before
