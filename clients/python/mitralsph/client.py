"""The API client: jobs, their event streams, frames, result downloads and parameter studies
(api/openapi.yaml). Standard library only; numpy is imported by frame() alone."""
import json
import os
import time
import urllib.parse

from .errors import ApiError, JobTimeout, ServerUnreachable, StreamBroken
from .progress import ProgressBar
from .sse import parse_stream
from .transport import _CONNECTION_ERRORS, Transport, raise_for_status

FINAL = ("succeeded", "failed", "cancelled")
_RETRIABLE = (429, 503)  # the server asks to come back later (Retry-After)
_FRAME_SHAPES = {"position": 2, "velocity": 2, "stress": 4}
_FRAME_TYPES = {"kind": "int32", "id": "int64"}


def _quote(s):
    return urllib.parse.quote(str(s), safe="")


class Client:
    """A client of one MitralSPH server.

    >>> c = Client("http://127.0.0.1:8080")
    >>> job = c.submit({"time": {"end": 0.1}}, tags=["demo"])
    >>> c.wait(job["id"])["status"]
    'succeeded'
    """

    def __init__(self, base_url="http://127.0.0.1:8080", token=None, timeout=30.0,
                 retries=5, retry_delay=0.5):
        self.transport = Transport(base_url, token, timeout)
        self.retries = retries          # reconnects of a broken stream or download
        self.retry_delay = retry_delay  # first pause between them (doubles, at most 5 s)

    @property
    def base_url(self):
        return self.transport.base_url

    def close(self):
        self.transport.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _json(self, method, path, body=None, headers=None):
        return self.transport.request(method, path, body, headers).json()

    def _pause(self, failures, error=None):
        delay = min(self.retry_delay * (2 ** (failures - 1)), 5.0)
        if isinstance(error, ApiError) and error.retry_after is not None:
            delay = min(max(delay, error.retry_after), 30.0)
        time.sleep(delay)

    # -- jobs --------------------------------------------------------------------------------

    def submit(self, scene, priority=None, tags=None, idempotency_key=None, limits=None):
        """Queues a job for `scene` (a merge patch on the default scene; {} is the default).
        Returns the job resource. With `idempotency_key`, a retried submission returns the
        same job instead of a second one."""
        body = {"scene": scene}
        if priority is not None:
            body["priority"] = priority
        if tags is not None:
            body["tags"] = list(tags)
        if limits is not None:
            body["limits"] = limits
        headers = {"Idempotency-Key": idempotency_key} if idempotency_key else None
        return self._json("POST", "/v1/jobs", body, headers)

    def get(self, job_id):
        return self._json("GET", f"/v1/jobs/{_quote(job_id)}")

    def defaults(self):
        """The server's default scene (the paper's case), every field filled in."""
        return self._json("GET", "/v1/scene/defaults")

    def scene(self, job_id):
        """The job's full scene, defaults filled in."""
        return self._json("GET", f"/v1/jobs/{_quote(job_id)}/scene")

    def list(self, status=None, tag=None, page_size=None):
        """Iterates over every job (newest first), following next_page_token to the end."""
        token = None
        while True:
            q = {k: v for k, v in (("status", status), ("tag", tag), ("page_size", page_size),
                                   ("page_token", token)) if v}
            page = self._json("GET", "/v1/jobs" + ("?" + urllib.parse.urlencode(q) if q else ""))
            yield from page["jobs"]
            token = page.get("next_page_token")
            if not token:
                return

    def cancel(self, job_id):
        return self._json("POST", f"/v1/jobs/{_quote(job_id)}/cancel")

    def delete(self, job_id):
        self.transport.request("DELETE", f"/v1/jobs/{_quote(job_id)}")

    def snapshots(self, job_id):
        return self._json("GET", f"/v1/jobs/{_quote(job_id)}/snapshots")["frames"]

    # -- event stream ------------------------------------------------------------------------

    def events(self, job_id, last_event_id=None, timeout=None):
        """Yields the job's events (mitralsph.sse.Event: id, type, data) from the SSE stream,
        replayed from the start or after `last_event_id`, until the job's final status event.
        A stream that breaks is reopened with Last-Event-ID, so no event is lost or repeated;
        after `retries` reconnects in a row without an event it raises StreamBroken.
        `timeout` (s) bounds the whole iteration (JobTimeout)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        return self._events(job_id, last_event_id, deadline)

    def _events(self, job_id, last, deadline):
        path = f"/v1/jobs/{_quote(job_id)}/events"
        failures = 0
        error = None
        while True:
            if deadline is not None and time.monotonic() >= deadline:
                raise JobTimeout(f"job {job_id}: no final status within the timeout")
            headers = {"Accept": "text/event-stream"}
            if last is not None:
                headers["Last-Event-ID"] = str(last)
            # Heartbeats come every ~15 s: a read silent for 60 s means a dead connection.
            read_timeout = 60.0
            if deadline is not None:
                read_timeout = max(0.05, min(read_timeout, deadline - time.monotonic()))
            conn = None
            try:
                conn, r = self.transport.open("GET", path, headers=headers, timeout=read_timeout)
                if r.status >= 400:
                    body = r.read()
                    raise_for_status(r.status, {k.lower(): v for k, v in r.getheaders()}, body)
                for ev in parse_stream(r):
                    failures = 0
                    if ev.id is not None:
                        last = ev.id
                    yield ev
                    if ev.type == "status" and isinstance(ev.data, dict) \
                            and ev.data.get("status") in FINAL:
                        return
                    if deadline is not None and time.monotonic() >= deadline:
                        raise JobTimeout(f"job {job_id}: no final status within the timeout")
                error = StreamBroken(f"job {job_id}: the event stream ended before the job did")
            except ApiError as e:
                if e.status not in _RETRIABLE:
                    raise
                error = e
            except (ServerUnreachable, *_CONNECTION_ERRORS) as e:
                error = e
            finally:
                if conn is not None:
                    conn.close()
            failures += 1
            if failures > self.retries:
                raise StreamBroken(f"job {job_id}: event stream lost after {self.retries} "
                                   f"reconnects (last event id {last}): {error}") from error
            if deadline is not None and time.monotonic() >= deadline:
                raise JobTimeout(f"job {job_id}: no final status within the timeout")
            self._pause(failures, error)

    def wait(self, job_id, timeout=None, progress=None):
        """Blocks until the job stops and returns its final resource. Draws a progress bar on
        stderr when it is a terminal (progress=True/False forces it). Raises JobTimeout."""
        job = self.get(job_id)
        if job["status"] in FINAL:
            return job
        bar = ProgressBar(label=job_id, enabled=progress)
        end_time = job.get("end_time")
        try:
            bar.update(job.get("progress", 0), job.get("sim_time"), end_time,
                       status=job["status"], force=True)
            for ev in self.events(job_id, timeout=timeout):
                if ev.type == "progress" and isinstance(ev.data, dict):
                    bar.update(ev.data.get("progress", ev.data.get("fraction", 0)),
                               ev.data.get("sim_time"), end_time, ev.data.get("eta_s"))
                elif ev.type == "status":
                    bar.update(1.0 if ev.data.get("status") == "succeeded" else 0.0,
                               status=ev.data.get("status"), force=True)
        finally:
            bar.close()
        return self.get(job_id)

    # -- frames and results ------------------------------------------------------------------

    def frame(self, job_id, k, fields=None, stride=None):
        """Frame k as a dict: frame, time, step, count, units, and a numpy array per field
        (position and velocity N x 2, stress N x 4, the others N). `fields`: names to fetch
        (default: all but stress); `stride`: keep particles whose id is a multiple of it."""
        import numpy as np

        q = {}
        if fields:
            q["fields"] = ",".join(fields)
        if stride:
            q["stride"] = str(int(stride))
        path = f"/v1/jobs/{_quote(job_id)}/snapshots/{int(k)}"
        if q:
            path += "?" + urllib.parse.urlencode(q)
        f = self._json("GET", path)
        out = {}
        for key, value in f.items():
            if isinstance(value, list):
                cols = _FRAME_SHAPES.get(key)
                arr = np.asarray(value, dtype=_FRAME_TYPES.get(key, "float64"))
                out[key] = arr.reshape(-1, cols) if cols else arr
            else:
                out[key] = value
        return out

    def download(self, job_id, path):
        """Downloads the job's HDF5 result to `path`. A broken transfer resumes with Range
        (and If-Range, so a changed file restarts from zero); an earlier interrupted call's
        `path.part` is resumed too. Returns the path."""
        path = os.fspath(path)
        part, tag_file = path + ".part", path + ".part.etag"
        url = f"/v1/jobs/{_quote(job_id)}/result"
        etag = None
        if os.path.exists(part) and os.path.exists(tag_file):
            with open(tag_file) as t:
                etag = t.read().strip() or None
        elif os.path.exists(part):
            os.remove(part)
        failures = 0
        error = None
        while True:
            have = os.path.getsize(part) if os.path.exists(part) else 0
            headers = {"Accept": "application/x-hdf5"}
            if have and etag:
                headers["Range"] = f"bytes={have}-"
                headers["If-Range"] = etag
            conn = None
            try:
                conn, r = self.transport.open("GET", url, headers=headers)
                hdrs = {k.lower(): v for k, v in r.getheaders()}
                if r.status == 416:
                    # What we have is already the whole file (or more): start over.
                    r.read()
                    os.remove(part)
                    etag = None
                    continue
                if r.status >= 400:
                    raise_for_status(r.status, hdrs, r.read())
                if r.status == 206:
                    total = int(hdrs["content-range"].rsplit("/", 1)[1])
                    mode = "ab"
                else:
                    length = hdrs.get("content-length")
                    total = int(length) if length is not None else None
                    mode = "wb"
                etag = hdrs.get("etag")
                with open(tag_file, "w") as t:
                    t.write(etag or "")
                with open(part, mode) as out:
                    while True:
                        chunk = r.read(1 << 16)
                        if not chunk:
                            break
                        out.write(chunk)
                        failures = 0
                size = os.path.getsize(part)
                if total is None or size == total:
                    os.replace(part, path)
                    os.remove(tag_file)
                    return path
                error = StreamBroken(f"got {size} of {total} bytes")
            except ApiError as e:
                if e.status not in _RETRIABLE:
                    raise
                error = e
            except (ServerUnreachable, *_CONNECTION_ERRORS) as e:
                error = e
            finally:
                if conn is not None:
                    conn.close()
            failures += 1
            if failures > self.retries:
                raise StreamBroken(f"download of job {job_id} failed after {self.retries} "
                                   f"retries; {part} holds what arrived: {error}") from error
            self._pause(failures, error)

    # -- parameter studies -------------------------------------------------------------------

    def study(self, base, sweep=None, variants=None, priority=None, tags=None, limits=None,
              idempotency_key=None):
        """Creates a parameter study: `sweep` maps JSON pointers into the scene to lists of
        values (every combination runs), or `variants` lists {pointer: value} dicts. Every
        variant is validated before any job is queued. Returns the study resource."""
        if (sweep is None) == (variants is None):
            raise ValueError("give exactly one of sweep and variants")
        body = {"base": base}
        if sweep is not None:
            body["sweep"] = {p: list(v) for p, v in sweep.items()}
        else:
            body["variants"] = [dict(v) for v in variants]
        if priority is not None:
            body["priority"] = priority
        if tags is not None:
            body["tags"] = list(tags)
        if limits is not None:
            body["limits"] = limits
        headers = {"Idempotency-Key": idempotency_key} if idempotency_key else None
        return self._json("POST", "/v1/studies", body, headers)

    def get_study(self, study_id):
        return self._json("GET", f"/v1/studies/{_quote(study_id)}")

    def cancel_study(self, study_id):
        return self._json("POST", f"/v1/studies/{_quote(study_id)}/cancel")

    def delete_study(self, study_id):
        self.transport.request("DELETE", f"/v1/studies/{_quote(study_id)}")

    def study_csv(self, study_id):
        """The study's table as the server's CSV text."""
        a = self.transport.request("GET", f"/v1/studies/{_quote(study_id)}/table.csv",
                                   headers={"Accept": "text/csv"})
        return a.body.decode()

    def wait_study(self, study_id, timeout=None, progress=None, interval=0.5):
        """Polls until every job of the study has stopped; returns the study resource."""
        deadline = None if timeout is None else time.monotonic() + timeout
        bar = ProgressBar(label=f"study {study_id}", enabled=progress)
        try:
            while True:
                s = self.get_study(study_id)
                done = sum(1 for j in s["jobs"] if j["status"] not in ("queued", "running"))
                bar.update(done / max(1, s["variants"]), status=f"{done}/{s['variants']} jobs")
                if s["status"] == "finished":
                    bar.update(1.0, status=f"{done}/{s['variants']} jobs", force=True)
                    return s
                if deadline is not None and time.monotonic() >= deadline:
                    raise JobTimeout(f"study {study_id}: {done} of {s['variants']} jobs stopped "
                                     "within the timeout")
                time.sleep(interval)
        finally:
            bar.close()

    def study_table(self, study_id, dataframe=None):
        """One row per job: id, status, the swept values (keyed by pointer), wall_s, and the
        summary numbers as "BODY.max_tip_displacement", "BODY.max_opening_angle_deg",
        "BODY.peak_force" and "peak_pressure_drop" (None where unknown). A pandas DataFrame
        when pandas is installed (dataframe=False forces the list of dicts)."""
        rows = study_rows(self.get_study(study_id))
        if dataframe is False:
            return rows
        try:
            import pandas
        except ImportError:
            if dataframe:
                raise
            return rows
        return pandas.DataFrame(rows)


SUMMARY_BODY_KEYS = ("max_tip_displacement", "max_opening_angle_deg", "peak_force")


def study_rows(study):
    """The study resource's jobs as flat rows (see Client.study_table)."""
    bodies = []
    for j in study["jobs"]:
        for name in ((j.get("summary") or {}).get("bodies") or {}):
            if name not in bodies:
                bodies.append(name)
    rows = []
    for j in study["jobs"]:
        row = {"id": j["id"], "status": j["status"]}
        for p in study["parameters"]:
            row[p] = j["values"].get(p)
        s = j.get("summary") or {}
        row["wall_s"] = s.get("wall_s", j.get("wall_s") if j["status"] in FINAL else None)
        for b in bodies:
            numbers = (s.get("bodies") or {}).get(b) or {}
            for key in SUMMARY_BODY_KEYS:
                row[f"{b}.{key}"] = numbers.get(key)
        row["peak_pressure_drop"] = s.get("peak_pressure_drop")
        rows.append(row)
    return rows


def load_scene(path):
    """Reads a scene (or job request with a "scene" member) from a JSON file."""
    with open(path) as f:
        doc = json.load(f)
    return doc
