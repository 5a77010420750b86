import subprocess

import pytest

from client_support import SOURCE_DIR, Server

import mitralsph


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """A real mitralsph-server on a loopback port, shared by a test module."""
    s = Server(tmp_path_factory.mktemp("srv") / "data", "--workers", "2",
               "--threads-per-job", "1", "--heartbeat-s", "1", "--progress-interval-s", "0.1",
               "--checkpoint-interval-s", "1", "--max-job-memory-mb", "512").start()
    yield s
    s.stop()


@pytest.fixture
def api(server):
    c = mitralsph.Client(f"http://127.0.0.1:{server.port}", retry_delay=0.05)
    yield c
    c.close()


@pytest.fixture(scope="session")
def venv(tmp_path_factory):
    """The README's way in, run as written: a venv that sees Debian's packages and an
    editable install of clients/python, with nothing downloaded. Yields the venv folder."""
    root = tmp_path_factory.mktemp("venv") / ".venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(root)],
                   check=True, timeout=300)
    r = subprocess.run([str(root / "bin" / "pip"), "install", "--no-build-isolation",
                        "--no-index", "-e", str(SOURCE_DIR / "clients" / "python")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    yield root
