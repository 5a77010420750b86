import pytest

from e2e_support import OpenApi, Server


@pytest.fixture(scope="session")
def openapi():
    return OpenApi()


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """One server shared by a test module: 2 workers, quick heartbeats and checkpoints."""
    s = Server(tmp_path_factory.mktemp("srv") / "data", "--workers", "2",
               "--threads-per-job", "1", "--heartbeat-s", "1", "--progress-interval-s", "0.1",
               "--checkpoint-interval-s", "1", "--max-job-memory-mb", "512",
               "--max-body-bytes", "262144").start()
    yield s
    s.stop()


@pytest.fixture
def client(server):
    c = server.client()
    yield c
    c.close()
