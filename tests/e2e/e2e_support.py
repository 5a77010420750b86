"""Helpers for the end-to-end tests: a real mitralsph-server process on a loopback port,
HTTP with the standard library, an SSE reader, and the OpenAPI response checker."""
import http.client
import json
import os
import pathlib
import signal
import socket
import subprocess
import threading
import time
import urllib.parse

import jsonschema
import yaml

SOURCE_DIR = pathlib.Path(os.environ.get("MITRALSPH_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))


def _build_dir():
    env = os.environ.get("MITRALSPH_BUILD_DIR")
    if env:
        return pathlib.Path(env)
    for name in ("build", "build-server"):
        if (SOURCE_DIR / name / "server" / "mitralsph-server").exists():
            return SOURCE_DIR / name
    return SOURCE_DIR / "build"


BUILD_DIR = _build_dir()
SERVER_BIN = BUILD_DIR / "server" / "mitralsph-server"

# A tiny, fast scene: the Poiseuille example (400 particles), shortened.
POISEUILLE = json.loads((SOURCE_DIR / "api" / "examples" / "poiseuille.json").read_text())


def tiny_scene(end=0.045, output_interval=0.0225):
    scene = json.loads(json.dumps(POISEUILLE))
    scene["time"]["end"] = end
    scene["time"]["output_interval"] = output_interval
    return scene


class Server:
    """One mitralsph-server process. `start()` waits for its `listening on` line."""

    def __init__(self, data_dir, *args):
        self.data_dir = pathlib.Path(data_dir)
        self.args = list(args)
        self.proc = None
        self.port = None
        self.stderr_path = self.data_dir.parent / (self.data_dir.name + ".stderr.log")

    def start(self, timeout=30):
        assert SERVER_BIN.exists(), f"build the server first: {SERVER_BIN}"
        self.data_dir.mkdir(parents=True, exist_ok=True)
        self._stderr = open(self.stderr_path, "ab")
        self.proc = subprocess.Popen(
            [str(SERVER_BIN), "--port", "0", "--data", str(self.data_dir), *self.args],
            stdout=subprocess.PIPE, stderr=self._stderr, text=True)
        line = [None]

        def read_first_line():
            line[0] = self.proc.stdout.readline()

        reader = threading.Thread(target=read_first_line, daemon=True)
        reader.start()
        reader.join(timeout)
        text = (line[0] or "").strip()
        if not text.startswith("listening on "):
            self.kill()
            raise RuntimeError(f"server did not start: {text!r}; stderr: {self.stderr()}")
        host, port = text[len("listening on "):].rsplit(":", 1)
        assert host == "127.0.0.1", text
        self.port = int(port)
        return self

    def stderr(self):
        try:
            return self.stderr_path.read_text(errors="replace")[-4000:]
        except OSError:
            return ""

    def stop(self, timeout=60):
        """SIGTERM and wait: the graceful path."""
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
                raise AssertionError("server did not stop within %s s after SIGTERM" % timeout)
        return self.proc.returncode if self.proc else None

    def kill(self):
        if self.proc and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

    def client(self, timeout=30):
        return Client(self.port, timeout)


class Response:
    def __init__(self, status, headers, body):
        self.status = status
        self.headers = headers
        self.body = body

    def header(self, name):
        return self.headers.get(name.lower())

    def json(self):
        return json.loads(self.body)

    def __repr__(self):
        return f"<{self.status} {self.body[:300]!r}>"


class Client:
    """HTTP/1.1 with keep-alive over one connection, reconnecting when the server closes."""

    def __init__(self, port, timeout=30):
        self.port = port
        self.timeout = timeout
        self.conn = None

    def _connection(self):
        if self.conn is None:
            self.conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=self.timeout)
        return self.conn

    def close(self):
        if self.conn:
            self.conn.close()
            self.conn = None

    def request(self, method, path, body=None, headers=None, retry=True):
        headers = dict(headers or {})
        if isinstance(body, (dict, list)):
            body = json.dumps(body).encode()
            headers.setdefault("Content-Type", "application/json")
        elif isinstance(body, str):
            body = body.encode()
        try:
            conn = self._connection()
            conn.request(method, path, body=body, headers=headers)
            r = conn.getresponse()
            data = r.read()
        except (ConnectionError, http.client.RemoteDisconnected, http.client.BadStatusLine):
            self.close()
            if not retry:
                raise
            return self.request(method, path, body, headers, retry=False)
        hdrs = {k.lower(): v for k, v in r.getheaders()}
        if hdrs.get("connection", "").lower() == "close":
            self.close()
        return Response(r.status, hdrs, data)

    def get(self, path, **kw):
        return self.request("GET", path, **kw)

    def post(self, path, body=None, **kw):
        return self.request("POST", path, body=body, **kw)

    def delete(self, path, **kw):
        return self.request("DELETE", path, **kw)

    def submit(self, scene=None, **fields):
        body = {"scene": tiny_scene() if scene is None else scene, **fields}
        r = self.post("/v1/jobs", body)
        assert r.status == 201, r
        return r.json()

    def wait_for(self, job_id, statuses=("succeeded", "failed", "cancelled"), timeout=120):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            job = self.get(f"/v1/jobs/{job_id}").json()
            if job["status"] in statuses:
                return job
            time.sleep(0.1)
        raise AssertionError(f"job {job_id} not {statuses} within {timeout} s: {job}")


def read_sse(port, path, headers=None, timeout=120, stop=None):
    """Reads an event stream until it ends (or `stop(event)` is true, or the deadline).
    Returns (events, comments) with events as dicts {id, event, data}."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    conn.request("GET", path, headers=headers or {})
    r = conn.getresponse()
    assert r.status == 200, (r.status, r.read())
    assert r.getheader("Content-Type").startswith("text/event-stream")
    events, comments, current = [], [], {}
    deadline = time.monotonic() + timeout
    try:
        while time.monotonic() < deadline:
            try:
                raw = r.readline()  # decodes the chunked framing
            except (socket.timeout, TimeoutError):
                break
            if not raw:
                break
            line = raw.decode().rstrip("\n")
            if line == "":
                if "event" in current or "data" in current:
                    current["data"] = json.loads(current.get("data", "null"))
                    events.append(current)
                    if stop and stop(current):
                        break
                current = {}
            elif line.startswith(":"):
                comments.append(line)
            else:
                name, _, value = line.partition(":")
                value = value[1:] if value.startswith(" ") else value
                if name in ("id", "event", "data", "retry"):
                    current[name] = value
    finally:
        conn.close()
    return events, comments


def wait_until(predicate, timeout, interval=0.05, what="condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class OpenApi:
    """Checks answers against api/openapi.yaml: the route, the status and the body schema."""

    def __init__(self):
        api = SOURCE_DIR / "api"
        self.doc = yaml.safe_load((api / "openapi.yaml").read_text())
        scene = json.loads((api / "scene.schema.json").read_text())
        base = (api / "openapi.yaml").resolve().as_uri()
        # Python's urljoin cannot resolve '#...' against a urn: base, so the scene schema's
        # own refs resolve against its file URI instead of its $id.
        scene.pop("$id", None)
        store = {(api / "scene.schema.json").resolve().as_uri(): scene}
        self.resolver = jsonschema.RefResolver(base, self.doc, store=store)

    def check(self, method, template, response):
        op = self.doc["paths"][template][method.lower()]
        spec = op["responses"].get(str(response.status))
        assert spec is not None, f"{method} {template} answered {response.status}, " \
                                 f"which openapi.yaml does not list: {response}"
        if "$ref" in spec:
            spec = self.resolver.resolve(spec["$ref"])[1]
        content = spec.get("content")
        if not content or not response.body:
            return
        ctype = (response.header("content-type") or "").split(";")[0].strip()
        assert ctype in content, f"{method} {template} {response.status}: content type " \
                                 f"{ctype} not in {list(content)}"
        if ctype.endswith("json"):
            schema = content[ctype]["schema"]
            validator = jsonschema.Draft202012Validator(schema, resolver=self.resolver)
            errors = sorted(validator.iter_errors(response.json()), key=lambda e: e.path)
            assert not errors, f"{method} {template} {response.status} breaks the schema: " + \
                "; ".join(f"{list(e.path)}: {e.message}" for e in errors[:5])


def assert_problem(response, status, pointer=None, parameter=None):
    assert response.status == status, response
    assert response.header("content-type").startswith("application/problem+json"), response
    p = response.json()
    assert p["status"] == status
    assert p["type"].startswith("urn:mitralsph:problem:")
    assert p["title"] and p.get("detail"), p
    if pointer is not None:
        pointers = [e.get("pointer") for e in p.get("errors", [])]
        assert pointer in pointers, f"no error at {pointer}: {p}"
    if parameter is not None:
        params = [e.get("parameter") for e in p.get("errors", [])]
        assert parameter in params, f"no error for parameter {parameter}: {p}"
    return p
