"""Server-Sent Events: a line parser over an http.client response (which undoes the chunked
framing), and Event, one parsed event."""
import json


class Event:
    __slots__ = ("id", "type", "data")

    def __init__(self, id, type, data):
        self.id = id
        self.type = type
        self.data = data

    def __repr__(self):
        return f"Event(id={self.id!r}, type={self.type!r}, data={self.data!r})"


def parse_stream(response):
    """Yields Event for each event of the stream until it ends; comments (heartbeats) and
    `retry:` lines are skipped. Raises the connection's error if it breaks mid-stream."""
    fields = {}
    data_lines = []
    while True:
        raw = response.readline()
        if not raw:
            return
        line = raw.decode("utf-8", errors="replace").rstrip("\r\n")
        if line == "":
            if data_lines or "event" in fields:
                text = "\n".join(data_lines)
                try:
                    data = json.loads(text) if text else None
                except ValueError:
                    data = text
                eid = fields.get("id")
                yield Event(int(eid) if eid and eid.isdigit() else eid,
                            fields.get("event", "message"), data)
            fields, data_lines = {}, []
            continue
        if line.startswith(":"):
            continue
        name, _, value = line.partition(":")
        if value.startswith(" "):
            value = value[1:]
        if name == "data":
            data_lines.append(value)
        elif name in ("id", "event"):
            fields[name] = value
