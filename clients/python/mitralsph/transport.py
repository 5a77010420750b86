"""HTTP/1.1 over the standard library: one keep-alive connection per client, JSON bodies,
problem+json errors turned into ApiError, and connection failures into ServerUnreachable."""
import http.client
import json
import socket
import urllib.parse

from .errors import ApiError, ServerUnreachable

_CONNECTION_ERRORS = (ConnectionError, http.client.RemoteDisconnected,
                      http.client.BadStatusLine, http.client.IncompleteRead, socket.timeout,
                      socket.gaierror, TimeoutError, OSError)


class Answer:
    """A response read to its end: status, headers (lower-case names) and body bytes."""

    def __init__(self, status, headers, body):
        self.status = status
        self.headers = headers
        self.body = body

    def json(self):
        return json.loads(self.body) if self.body else None


def raise_for_status(status, headers, body):
    if status < 400:
        return
    problem = None
    ctype = headers.get("content-type", "")
    if "json" in ctype and body:
        try:
            problem = json.loads(body)
        except ValueError:
            problem = None
    raise ApiError(status, problem, headers, body)


class Transport:
    def __init__(self, base_url, token=None, timeout=30.0):
        u = urllib.parse.urlsplit(base_url)
        if u.scheme not in ("http", "https") or not u.hostname:
            raise ValueError(f"base_url must be http(s)://host[:port], got {base_url!r}")
        self.scheme = u.scheme
        self.host = u.hostname
        self.port = u.port or (443 if u.scheme == "https" else 80)
        self.prefix = u.path.rstrip("/")
        self.base_url = base_url.rstrip("/")
        self.token = token
        self.timeout = timeout
        self._conn = None

    def new_connection(self, timeout=None):
        cls = http.client.HTTPSConnection if self.scheme == "https" else http.client.HTTPConnection
        return cls(self.host, self.port, timeout=self.timeout if timeout is None else timeout)

    def headers(self, extra=None):
        h = {"Accept": "application/json"}
        if self.token:
            h["Authorization"] = f"Bearer {self.token}"
        h.update(extra or {})
        return h

    def close(self):
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def open(self, method, path, body=None, headers=None, timeout=None):
        """Sends a request on a fresh connection and returns (connection, response) with the
        body unread: for streams and downloads."""
        conn = self.new_connection(timeout)
        try:
            conn.request(method, self.prefix + path, body=body, headers=self.headers(headers))
            return conn, conn.getresponse()
        except _CONNECTION_ERRORS as e:
            conn.close()
            raise ServerUnreachable(f"cannot reach {self.base_url}: {e}") from e

    def request(self, method, path, body=None, headers=None):
        """One request on the kept-alive connection. A connection the server closed while idle
        is reopened once; a request that never reached an answer raises ServerUnreachable."""
        headers = dict(headers or {})
        if body is not None and not isinstance(body, (bytes, str)):
            body = json.dumps(body).encode()
            headers.setdefault("Content-Type", "application/json")
        last = None
        for attempt in range(2):
            reused = self._conn is not None
            if not reused:
                self._conn = self.new_connection()
            try:
                self._conn.request(method, self.prefix + path, body=body,
                                   headers=self.headers(headers))
                r = self._conn.getresponse()
                data = r.read()
            except _CONNECTION_ERRORS as e:
                self.close()
                last = e
                # A kept-alive connection may have been closed by the server between requests
                # (idle timeout): retry once on a new one. A fresh connection failing is final.
                if attempt == 0 and reused:
                    continue
                raise ServerUnreachable(f"cannot reach {self.base_url}: {e}") from e
            hdrs = {k.lower(): v for k, v in r.getheaders()}
            if hdrs.get("connection", "").lower() == "close":
                self.close()
            raise_for_status(r.status, hdrs, data)
            return Answer(r.status, hdrs, data)
        raise ServerUnreachable(f"cannot reach {self.base_url}: {last}")
