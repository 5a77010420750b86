"""Helpers for the client tests: the e2e server fixture's pieces, scenes, and a loopback TCP
proxy in front of the real server that can cut connections part-way, so the client's resume
paths (SSE with Last-Event-ID, downloads with Range) meet a real broken connection."""
import pathlib
import socket
import sys
import threading

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "e2e"))

from e2e_support import SOURCE_DIR, Server, free_port, tiny_scene, wait_until  # noqa: E402,F401

sys.path.insert(0, str(SOURCE_DIR / "clients" / "python"))


def plate_scene(shear_modulus=7.15e5, gravity=2.0, end=0.2, dx=0.005, output_interval=0.01):
    """A solid-only cantilever (the oscillating-plate case, Gray et al. 2001: L = 0.2 m,
    H = 0.02 m) bending under a body force: an elastic body with real tip motion, no fluid."""
    clamp = 4 * dx
    sym = {"type": "symmetry"}
    return {
        "fluid": None,
        "domain": {"length": 0.3, "height": 0.2, "left": sym, "right": sym, "bottom": sym,
                   "top": sym},
        "bodies": [{
            "name": "plate", "kind": "elastic",
            "shape": {"type": "rectangle", "min": [0.0, 0.09], "max": [clamp + 0.2, 0.11]},
            "clamp": {"type": "rectangle", "min": [0.0, 0.09 - dx], "max": [clamp, 0.11 + dx]},
            "material": {"density": 1000.0, "shear_modulus": shear_modulus,
                         "poisson_ratio": 0.3975, "artificial_stress": 0.3},
        }],
        "body_force": {"mean": [0.0, -gravity], "amplitude": [0.0, 0.0],
                       "waveform": "constant"},
        "resolution": {"dx": dx},
        "time": {"end": end, "output_interval": output_interval},
    }


class CuttingProxy:
    """Forwards 127.0.0.1:port to the server. The first `cuts` connections are closed after
    `cut_after` bytes of the server's answer have been passed on; later ones pass whole.
    `requests` keeps each connection's request head (bytes) for the tests to inspect."""

    def __init__(self, upstream_port, cut_after, cuts):
        self.upstream_port = upstream_port
        self.cut_after = cut_after
        self.cuts = cuts
        self.requests = []
        self.cut_done = 0
        self._lock = threading.Lock()
        self._sock = socket.socket()
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._sock.bind(("127.0.0.1", 0))
        self._sock.listen(16)
        self._sock.settimeout(0.2)
        self.port = self._sock.getsockname()[1]
        self._stop = threading.Event()
        self._threads = []
        t = threading.Thread(target=self._accept, daemon=True)
        t.start()
        self._threads.append(t)

    @property
    def url(self):
        return f"http://127.0.0.1:{self.port}"

    def close(self):
        self._stop.set()
        self._sock.close()
        for t in self._threads:
            t.join(5)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _accept(self):
        while not self._stop.is_set():
            try:
                conn, _ = self._sock.accept()
            except (socket.timeout, OSError):
                continue
            with self._lock:
                cut = self.cut_done < self.cuts
                if cut:
                    self.cut_done += 1
            t = threading.Thread(target=self._serve, args=(conn, cut), daemon=True)
            t.start()
            self._threads.append(t)

    def _serve(self, client, cut):
        up = socket.create_connection(("127.0.0.1", self.upstream_port), timeout=30)
        up.settimeout(0.2)  # short, so the pump notices at once when the client has gone
        client.settimeout(None)  # an event stream's client sends nothing for a long time
        head = bytearray()
        logged = [False]
        done = threading.Event()

        def upstream():  # client -> server, remembering the request head
            try:
                while not done.is_set():
                    data = client.recv(65536)
                    if not data:
                        break
                    if len(head) < 8192:
                        head.extend(data[:8192 - len(head)])
                        if b"\r\n\r\n" in head and not logged[0]:
                            logged[0] = True
                            with self._lock:
                                self.requests.append(bytes(head.split(b"\r\n\r\n")[0]))
                    up.sendall(data)
            except OSError:
                pass
            finally:
                done.set()

        t = threading.Thread(target=upstream, daemon=True)
        t.start()
        sent = 0
        try:
            while not done.is_set():
                try:
                    data = up.recv(65536)
                except socket.timeout:
                    continue
                if not data:
                    break
                if cut and sent + len(data) >= self.cut_after:
                    client.sendall(data[:max(0, self.cut_after - sent)])
                    break
                client.sendall(data)
                sent += len(data)
        except OSError:
            pass
        finally:
            done.set()
            for s in (client, up):
                try:
                    s.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
                s.close()
            t.join(5)


def header(request_head, name):
    """A header's value in a raw request head, or None."""
    for line in request_head.split(b"\r\n")[1:]:
        k, _, v = line.partition(b":")
        if k.strip().lower() == name.lower().encode():
            return v.strip().decode()
    return None
