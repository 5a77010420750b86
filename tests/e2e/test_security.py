"""Security against a real server on loopback with --auth required: tokens and roles, tenants,
quotas, TLS with a certificate made here, slowloris clients, oversized bodies, revocation."""
import http.client
import socket
import ssl
import subprocess
import time

import pytest

from e2e_support import SERVER_BIN, Client, Server, assert_problem, tiny_scene

LONG_END = 4.0  # simulated seconds: long enough to stay queued or running during a test
QUOTA_ACTIVE_JOBS = 3


def create_token(data_dir, name, role, tenant=None):
    args = [str(SERVER_BIN), "token", "create", "--data", str(data_dir), "--name", name,
            "--role", role]
    if tenant:
        args += ["--tenant", tenant]
    r = subprocess.run(args, capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr
    token = r.stdout.strip()
    assert token.startswith("msph_"), r.stdout
    return token


class TokenClient(Client):
    """A Client that sends `Authorization: Bearer <token>` with every request."""

    def __init__(self, port, token, timeout=30):
        super().__init__(port, timeout)
        self.token = token

    def request(self, method, path, body=None, headers=None, retry=True):
        headers = dict(headers or {})
        if self.token:
            headers.setdefault("Authorization", f"Bearer {self.token}")
        return super().request(method, path, body, headers, retry)


@pytest.fixture(scope="module")
def secure(tmp_path_factory):
    data = tmp_path_factory.mktemp("secure") / "data"
    data.mkdir(parents=True)
    tokens = {
        "a_submit": create_token(data, "alice", "submit", "A"),
        "a_read": create_token(data, "alice-reader", "read", "A"),
        "b_submit": create_token(data, "bob", "submit", "B"),
        "q_submit": create_token(data, "quota-user", "submit", "Q"),
        "admin": create_token(data, "ops", "admin", "ops"),
    }
    s = Server(data, "--auth", "required", "--workers", "1", "--threads-per-job", "1",
               "--max-body-bytes", "262144", "--max-job-memory-mb", "512",
               "--quota-active-jobs", str(QUOTA_ACTIVE_JOBS),
               "--max-connections-per-address", "400", "--max-connections", "600").start()
    s.tokens = tokens
    yield s
    s.stop()


def client_for(server, name):
    return TokenClient(server.port, server.tokens[name] if name else None)


def test_no_token_is_401(secure):
    c = client_for(secure, None)
    checked = []
    for method, path in [("GET", "/v1/jobs"), ("POST", "/v1/jobs"), ("GET", "/v1/jobs/x"),
                         ("GET", "/metrics"), ("POST", "/v1/scene/check")]:
        r = c.request(method, path, body={} if method == "POST" else None)
        p = assert_problem(r, 401)
        assert r.header("www-authenticate").startswith("Bearer"), r.headers
        assert any(e.get("parameter") == "Authorization" for e in p["errors"]), p
        checked.append(f"{method} {path}")
    bad = TokenClient(secure.port, "msph_0123456789abcdef_" + "0" * 64)
    assert_problem(bad.get("/v1/jobs"), 401)
    assert c.get("/healthz").status == 200, "load balancers probe /healthz without a token"
    admin = client_for(secure, "admin")
    assert_problem(client_for(secure, "a_submit").get("/metrics"), 403)
    assert admin.get("/metrics").status == 200
    print(f"401 without a token on {', '.join(checked)} and with a forged one; /healthz open; "
          f"/metrics 403 for submit, 200 for admin")


def test_read_token_cannot_submit(secure):
    reader = client_for(secure, "a_read")
    r = reader.post("/v1/jobs", {"scene": tiny_scene()})
    p = assert_problem(r, 403)
    assert "read" in p["detail"] and "submit" in p["detail"], p
    assert reader.get("/v1/jobs").status == 200
    print(f"read token: POST /v1/jobs -> {r.status} ({p['detail']}); GET /v1/jobs -> 200")


def test_other_tenant_cannot_see_cancel_or_delete(secure):
    a, b = client_for(secure, "a_submit"), client_for(secure, "b_submit")
    job = a.submit(tiny_scene(end=LONG_END))
    jid = job["id"]
    try:
        statuses = {}
        for what, r in [("get", b.get(f"/v1/jobs/{jid}")),
                        ("scene", b.get(f"/v1/jobs/{jid}/scene")),
                        ("events", b.get(f"/v1/jobs/{jid}/events")),
                        ("snapshots", b.get(f"/v1/jobs/{jid}/snapshots")),
                        ("cancel", b.post(f"/v1/jobs/{jid}/cancel")),
                        ("delete", b.delete(f"/v1/jobs/{jid}"))]:
            assert_problem(r, 404)
            statuses[what] = r.status
        listed_b = [j["id"] for j in b.get("/v1/jobs?page_size=100").json()["jobs"]]
        listed_a = [j["id"] for j in a.get("/v1/jobs?page_size=100").json()["jobs"]]
        assert jid not in listed_b and jid in listed_a
        # The job is untouched: still A's, not cancelled.
        assert a.get(f"/v1/jobs/{jid}").json()["status"] in ("queued", "running")
        # A reader of tenant A sees it; it is the tenant, not the token, that owns a job.
        assert client_for(secure, "a_read").get(f"/v1/jobs/{jid}").status == 200
        print(f"tenant B on A's job: {statuses}; B's listing has {len(listed_b)} job(s), "
              f"none of A's; A's has {len(listed_a)}")
    finally:
        a.post(f"/v1/jobs/{jid}/cancel")
        a.wait_for(jid, timeout=30)
        assert a.delete(f"/v1/jobs/{jid}").status == 204


def test_quota_of_active_jobs_is_429_with_retry_after(secure):
    q = client_for(secure, "q_submit")
    ids = [q.submit(tiny_scene(end=LONG_END))["id"] for _ in range(QUOTA_ACTIVE_JOBS)]
    try:
        r = q.post("/v1/jobs", {"scene": tiny_scene()})
        p = assert_problem(r, 429)
        retry = r.header("retry-after")
        assert retry and int(retry) > 0, r.headers
        assert p["quota"] == "active_jobs" and p["limit"] == QUOTA_ACTIVE_JOBS, p
        assert "active_jobs" in p["detail"]
        # Another tenant is not held back by Q's quota.
        other = client_for(secure, "b_submit").submit(tiny_scene(end=LONG_END))
        client_for(secure, "b_submit").post(f"/v1/jobs/{other['id']}/cancel")
        print(f"job {QUOTA_ACTIVE_JOBS + 1} of tenant Q -> 429, Retry-After {retry} s, "
              f"quota {p['quota']} (used {p['used']} of {p['limit']}); tenant B still submits")
    finally:
        for jid in ids:
            q.post(f"/v1/jobs/{jid}/cancel")
        for jid in ids:
            q.wait_for(jid, timeout=30)
    # A slot is free again once a job has stopped.
    again = q.submit(tiny_scene(end=LONG_END))
    q.post(f"/v1/jobs/{again['id']}/cancel")


def make_certificates(folder):
    """A CA and a server certificate for 127.0.0.1 signed by it, with the openssl CLI."""
    def run(*args):
        r = subprocess.run(["openssl", *args], capture_output=True, text=True, timeout=60,
                           cwd=folder)
        assert r.returncode == 0, r.stderr
    run("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key", "-out", "ca.pem",
        "-days", "2", "-subj", "/CN=MitralSPH test CA")
    run("req", "-newkey", "rsa:2048", "-nodes", "-keyout", "server.key", "-out", "server.csr",
        "-subj", "/CN=127.0.0.1")
    (folder / "san.ext").write_text("subjectAltName=IP:127.0.0.1\n")
    run("x509", "-req", "-in", "server.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
        "-CAcreateserial", "-out", "server.pem", "-days", "2", "-extfile", "san.ext")
    return folder / "ca.pem", folder / "server.pem", folder / "server.key"


def test_tls_with_a_certificate_made_here(tmp_path):
    ca, cert, key = make_certificates(tmp_path)
    data = tmp_path / "data"
    data.mkdir()
    token = create_token(data, "tls-user", "submit", "T")
    s = Server(data, "--auth", "required", "--tls-cert", str(cert), "--tls-key", str(key),
               "--workers", "1").start()
    try:
        ctx = ssl.create_default_context(cafile=str(ca))
        conn = http.client.HTTPSConnection("127.0.0.1", s.port, context=ctx, timeout=10)
        conn.request("GET", "/healthz")
        r = conn.getresponse()
        assert r.status == 200, r.read()
        r.read()
        version, cipher = conn.sock.version(), conn.sock.cipher()[0]
        conn.request("GET", "/v1/jobs", headers={"Authorization": f"Bearer {token}"})
        r = conn.getresponse()
        assert r.status == 200 and b"jobs" in r.read()
        conn.request("GET", "/v1/jobs")
        r = conn.getresponse()
        assert r.status == 401
        r.read()
        conn.close()
        # A client that does not trust our CA refuses the server.
        with pytest.raises(ssl.SSLCertVerificationError):
            strict = http.client.HTTPSConnection("127.0.0.1", s.port, timeout=10,
                                                 context=ssl.create_default_context())
            strict.request("GET", "/healthz")
        # Plain HTTP on the HTTPS port gets no HTTP answer.
        with socket.create_connection(("127.0.0.1", s.port), timeout=5) as plain:
            plain.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            try:
                answer = plain.recv(100)
            except (ConnectionResetError, socket.timeout, TimeoutError):
                answer = b""
            assert not answer.startswith(b"HTTP/1.1 200")
        print(f"HTTPS with the test CA: {version}, {cipher}; /healthz 200, /v1/jobs 200 with "
              f"a token and 401 without; untrusted CA refused; plain HTTP not served")
    finally:
        s.stop()


def test_slowloris_connections_do_not_starve_a_normal_client(secure):
    slow = []
    try:
        for _ in range(200):
            sock = socket.create_connection(("127.0.0.1", secure.port), timeout=5)
            sock.sendall(b"GET /v1/jobs HTTP/1.1\r\nHost: x\r\n")
            slow.append(sock)
        c = client_for(secure, "a_read")
        latencies = []
        t_end = time.monotonic() + 3.0
        n = 0
        while time.monotonic() < t_end and n < 200:
            # Every slow client trickles one more header line between our requests.
            for sock in slow[n % 10::10]:
                sock.sendall(b"X-Slow: 1\r\n")
            t0 = time.monotonic()
            r = c.get("/v1/jobs")
            latencies.append(time.monotonic() - t0)
            assert r.status == 200, r
            n += 1
            time.sleep(0.05)
        # The slow connections were held open all along (none was refused or closed).
        open_count = 0
        for sock in slow:
            sock.setblocking(False)
            try:
                sock.recv(1)  # an answer or the end: the server gave this one up
            except BlockingIOError:
                open_count += 1  # nothing to read: still waiting for its headers
            except ConnectionResetError:
                pass
        worst = max(latencies)
        print(f"{open_count} of 200 slowloris connections open; {len(latencies)} requests of a "
              f"normal client answered, worst {worst * 1000:.1f} ms, median "
              f"{sorted(latencies)[len(latencies) // 2] * 1000:.1f} ms")
        assert open_count == 200
        assert worst < 1.0
    finally:
        for sock in slow:
            sock.close()


def test_100_mb_body_is_refused_with_413_unread(secure):
    token = secure.tokens["a_submit"]
    size = 100 * 1024 * 1024
    with socket.create_connection(("127.0.0.1", secure.port), timeout=10) as sock:
        t0 = time.monotonic()
        sock.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     b"Authorization: Bearer " + token.encode() +
                     b"\r\nContent-Length: " + str(size).encode() + b"\r\n\r\n")
        # Not one byte of the body is sent before the answer.
        answer = b""
        while b"\r\n\r\n" not in answer:
            chunk = sock.recv(65536)
            if not chunk:
                break
            answer += chunk
        took = time.monotonic() - t0
        assert answer.startswith(b"HTTP/1.1 413"), answer[:200]
        assert b"application/problem+json" in answer
        # The server then stops reading: pushing the body stalls or fails well before 100 MB.
        sock.settimeout(2)
        sent = 0
        block = b"x" * 65536
        try:
            while sent < size:
                sent += sock.send(block)
        except (BrokenPipeError, ConnectionResetError, socket.timeout, TimeoutError):
            pass
    print(f"413 after {took * 1000:.1f} ms with 0 body bytes sent; the server then took "
          f"{sent / 1e6:.1f} MB (socket buffers and a bounded drain) of the 100 MB")
    assert sent < size / 4


def test_token_revocation_takes_effect_at_once(secure):
    token = create_token(secure.data_dir, "short-lived", "read", "A")
    c = TokenClient(secure.port, token)
    assert c.get("/v1/jobs").status == 200
    listed = subprocess.run([str(SERVER_BIN), "token", "list", "--data", str(secure.data_dir)],
                            capture_output=True, text=True, timeout=30)
    assert "short-lived" in listed.stdout and token not in listed.stdout, \
        "the list shows tokens by id, never the secret"
    t0 = time.monotonic()
    r = subprocess.run([str(SERVER_BIN), "token", "revoke", "--data", str(secure.data_dir),
                        "--name", "short-lived"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr
    after = c.get("/v1/jobs")  # the same keep-alive connection, right after the command
    took = time.monotonic() - t0
    p = assert_problem(after, 401)
    assert "revoked" in p["detail"], p
    print(f"revoked by `token revoke`; the next request ({took * 1000:.0f} ms later, same "
          f"connection) -> 401: {p['detail']}")
