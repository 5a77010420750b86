"""Exceptions. Every answer of the server that is an error becomes one `ApiError` carrying the
problem+json fields (RFC 9457); a server that cannot be reached is `ServerUnreachable`."""


class MitralSPHError(Exception):
    """Base class of the client's exceptions."""


class ApiError(MitralSPHError):
    """The server answered with an error status (4xx/5xx).

    Attributes: status, type, title, detail, instance, errors (a list of
    {pointer|parameter, message, rule}), problem (the whole problem object) and headers.
    """

    def __init__(self, status, problem=None, headers=None, body=b""):
        problem = problem if isinstance(problem, dict) else {}
        self.status = status
        self.problem = problem
        self.headers = dict(headers or {})
        self.type = problem.get("type", "about:blank")
        self.title = problem.get("title") or f"HTTP {status}"
        self.detail = problem.get("detail") or (body[:500].decode(errors="replace")
                                                if body else "")
        self.instance = problem.get("instance")
        self.errors = list(problem.get("errors") or [])
        super().__init__(self._message())

    def _message(self):
        text = f"{self.status} {self.title}"
        if self.detail:
            text += f": {self.detail}"
        for e in self.errors[:10]:
            where = e.get("pointer") if "pointer" in e else e.get("parameter", "")
            text += f"\n  {where or '(body)'}: {e.get('message', '')}"
        return text

    @property
    def retry_after(self):
        """Seconds from the Retry-After header, or None."""
        value = self.headers.get("retry-after")
        try:
            return float(value) if value is not None else None
        except ValueError:
            return None


class ServerUnreachable(MitralSPHError, ConnectionError):
    """No connection to the server (refused, reset before an answer, name not found)."""


class StreamBroken(MitralSPHError, ConnectionError):
    """A stream or download broke and could not be resumed within the allowed attempts."""


class JobTimeout(MitralSPHError, TimeoutError):
    """wait() ran past its timeout; the job goes on running on the server."""
