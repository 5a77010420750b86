"""Caps beside the issue's security list: connections per address, event streams per tenant,
no auth off beyond loopback, and a scene too fine to build refused before it is built."""
import http.client
import socket
import subprocess
import time

from e2e_support import SERVER_BIN, Server, assert_problem, tiny_scene


def test_connections_past_the_per_address_cap_get_429_at_once(tmp_path):
    s = Server(tmp_path / "data", "--max-connections-per-address", "5", "--workers", "1").start()
    held = []
    try:
        for _ in range(5):
            held.append(socket.create_connection(("127.0.0.1", s.port), timeout=5))
        time.sleep(0.2)
        with socket.create_connection(("127.0.0.1", s.port), timeout=5) as extra:
            t0 = time.monotonic()
            answer = extra.recv(4096)  # before sending anything
            took = time.monotonic() - t0
        assert answer.startswith(b"HTTP/1.1 429"), answer[:100]
        assert b"retry-after" in answer.lower()
        # Another loopback address is another client: it is served.
        other = socket.socket()
        other.bind(("127.0.0.2", 0))
        other.settimeout(5)
        other.connect(("127.0.0.1", s.port))
        other.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
        assert other.recv(4096).startswith(b"HTTP/1.1 200")
        other.close()
        print(f"6th connection from 127.0.0.1 answered 429 in {took * 1000:.1f} ms without "
              f"sending a request; 127.0.0.2 served")
    finally:
        for sock in held:
            sock.close()
        s.stop()


def test_event_streams_past_the_per_tenant_cap_get_429(tmp_path):
    s = Server(tmp_path / "data", "--max-event-streams-per-tenant", "2", "--workers", "1").start()
    c = s.client()
    opened = []
    try:
        job = c.submit(tiny_scene(end=4.0))
        for _ in range(2):
            conn = http.client.HTTPConnection("127.0.0.1", s.port, timeout=10)
            conn.request("GET", f"/v1/jobs/{job['id']}/events")
            assert conn.getresponse().status == 200
            opened.append(conn)
        r = c.get(f"/v1/jobs/{job['id']}/events")
        p = assert_problem(r, 429)
        assert r.header("retry-after") and "event streams" in p["detail"], p
        opened.pop().close()
        time.sleep(0.5)
        conn = http.client.HTTPConnection("127.0.0.1", s.port, timeout=10)
        conn.request("GET", f"/v1/jobs/{job['id']}/events")
        assert conn.getresponse().status == 200, "a closed stream gives its slot back"
        opened.append(conn)
        c.post(f"/v1/jobs/{job['id']}/cancel")
        print(f"3rd stream of the tenant -> 429 ({p['detail']}); after one closed, 200")
    finally:
        for conn in opened:
            conn.close()
        c.close()
        s.stop()


def test_auth_off_is_refused_beyond_loopback(tmp_path):
    r = subprocess.run([str(SERVER_BIN), "--listen", "0.0.0.0", "--port", "0", "--data",
                        str(tmp_path / "data")], capture_output=True, text=True, timeout=20)
    assert r.returncode != 0
    assert "--auth required" in r.stderr, r.stderr
    print(f"--listen 0.0.0.0 with auth off: exit {r.returncode}: {r.stderr.strip()[:120]}")


def test_a_scene_too_fine_to_build_is_refused_at_once(server, client):
    scene = tiny_scene()
    scene["resolution"] = {"dx": 1e-7}
    t0 = time.monotonic()
    r = client.post("/v1/scene/check", scene)
    took = time.monotonic() - t0
    p = assert_problem(r, 422, pointer="/resolution/dx")
    assert took < 2, "the lattice bound answers before any particle is built"
    r = client.post("/v1/jobs", {"scene": scene})
    assert_problem(r, 422, pointer="/scene/resolution/dx")
    print(f"dx = 1e-7: 422 in {took * 1000:.0f} ms: {p['detail']}")
