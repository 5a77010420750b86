import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "e2e"))  # the real-server helpers the local tests use

from e2e_support import BUILD_DIR, OpenApi, Server, wait_until  # noqa: E402
from slurm_cluster import SlurmCluster  # noqa: E402

SOLVER_BIN = BUILD_DIR / "solver" / "mitralsph"


@pytest.fixture(scope="session")
def openapi():
    return OpenApi()


@pytest.fixture(scope="session")
def cluster():
    c = SlurmCluster().start()
    # The server runs sbatch & co. with its environment: it must reach this cluster.
    os.environ["SLURM_CONF"] = c.env["SLURM_CONF"]
    try:
        yield c
    finally:
        c.stop()
        c.remove()


def slurm_server(data_dir, *extra):
    assert SOLVER_BIN.exists(), f"build the solver CLI first: {SOLVER_BIN}"
    return Server(data_dir, "--executor", "slurm", "--solver-bin", str(SOLVER_BIN),
                  "--slurm-poll-s", "0.3", "--threads-per-job", "1",
                  "--checkpoint-interval-s", "0.3", "--progress-interval-s", "0.1",
                  "--heartbeat-s", "1", "--slurm-max-running", "2", *extra)


@pytest.fixture(scope="module")
def server(cluster):
    # The data folder plays the shared storage: the cluster's folder is searchable by all.
    s = slurm_server(cluster.dir / "data-shared").start()
    yield s
    s.stop()


@pytest.fixture
def client(server):
    c = server.client()
    yield c
    # A test that failed part-way leaves its jobs behind, and they would hold the next test's
    # slots (--slurm-max-running 2; in CI one failure failed the test after it too): what is
    # still queued or running is cancelled, and waited for (bounded).
    try:
        def active():
            return [j["id"] for status in ("queued", "running")
                    for j in c.get(f"/v1/jobs?status={status}&page_size=100").json()["jobs"]]
        for job_id in active():
            c.post(f"/v1/jobs/{job_id}/cancel")
        wait_until(lambda: not active(), 60, what="the jobs a test left to stop")
    finally:
        c.close()
