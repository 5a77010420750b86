"""The service against `--executor slurm` on a real one-node Slurm cluster (conftest.py):
the API a curl user sees is the local executor's, while each job runs as a Slurm batch job
of `mitralsph run` that records its progress and frames in the job's folder."""
import io
import json
import time

import h5py
import numpy as np

from e2e_support import read_sse, tiny_scene, wait_until
from conftest import slurm_server

FINAL = ("succeeded", "failed", "cancelled")


def fluid_scene(end, output_interval):
    scene = tiny_scene(end=end, output_interval=output_interval)
    scene["bodies"] = []  # fluid only: elastic bodies in a fluid are refused for now
    return scene


def slurm_jobs(cluster, job_id, all_states=True):
    return cluster.jobs_named(f"mitralsph-{job_id}", all_states)


def frames_of(client, job_id):
    return client.get(f"/v1/jobs/{job_id}/snapshots").json()["frames"]


def frame(client, job_id, index, fields="position,velocity,pressure,id"):
    r = client.get(f"/v1/jobs/{job_id}/snapshots/{index}?fields={fields}")
    assert r.status == 200, r
    return r.json()


def run_log(server, job_id):
    path = server.data_dir / "jobs" / job_id / "events.ndjson"
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.endswith("}")]


def test_a_job_runs_as_a_slurm_job_with_sse_to_completion_and_its_hdf5_result(
        cluster, server, client, openapi):
    job = client.submit(fluid_scene(0.3, 0.05))
    assert job["status"] == "queued"
    events, _ = read_sse(server.port, f"/v1/jobs/{job['id']}/events", timeout=120,
                         stop=lambda e: e["event"] == "status" and e["data"]["status"] in FINAL)
    statuses = [e["data"]["status"] for e in events if e["event"] == "status"]
    assert statuses[-1] == "succeeded", (statuses, server.stderr())
    assert "running" in statuses
    progress = [e["data"] for e in events if e["event"] == "progress"]
    assert progress, "no progress event came through"
    assert all(0 <= p["progress"] <= 1 for p in progress), progress[:3]
    snapshots = [e["data"]["frame"] for e in events if e["event"] == "snapshot"]
    assert snapshots == list(range(7)), snapshots  # t = 0, 0.05 ... 0.3

    # It ran in Slurm, not in the server.
    runs = slurm_jobs(cluster, job["id"])
    assert [state for _, state in runs] == ["COMPLETED"], runs
    done = client.get(f"/v1/jobs/{job['id']}").json()
    openapi.check("GET", "/v1/jobs/{id}", client.get(f"/v1/jobs/{job['id']}"))
    assert done["status"] == "succeeded" and done["frames"] == 7 and done["progress"] == 1.0

    r = client.get(f"/v1/jobs/{job['id']}/result")
    assert r.status == 200 and r.body[:4] == b"\x89HDF", r
    with h5py.File(io.BytesIO(r.body), "r") as h5:
        snaps = h5["snapshots"]
        assert int(snaps.attrs["frames_complete"]) == 7
        served = frame(client, job["id"], 6)
        np.testing.assert_array_equal(np.asarray(served["position"]),
                                      snaps["000006"]["position"][()])
    # The per-frame files of the running job are gone; frames come from the closed result.
    assert not (server.data_dir / "jobs" / job["id"] / "frames").exists()


def test_frames_are_served_while_the_node_still_writes(cluster, server, client):
    job = client.submit(fluid_scene(1.5, 0.1))
    seen = wait_until(lambda: (lambda j: j if j["status"] == "running" and j["frames"] >= 3
                               else None)(client.get(f"/v1/jobs/{job['id']}").json()),
                      120, what="a running job with three frames")
    assert [s for _, s in slurm_jobs(cluster, job["id"])] == ["RUNNING"]
    early = frame(client, job["id"], 2)
    assert early["frame"] == 2 and early["count"] > 0
    still = client.get(f"/v1/jobs/{job['id']}").json()
    assert still["status"] == "running", "the frame was read after the run ended, not during"
    print(f"frame 2 read while running at step {seen['step']} ({seen['frames']} frames)")
    done = client.wait_for(job["id"], timeout=180)
    assert done["status"] == "succeeded", done
    # What was served while running is what the finished result holds.
    late = frame(client, job["id"], 2)
    assert late["position"] == early["position"] and late["id"] == early["id"]


def test_cancel_removes_the_slurm_job(cluster, server, client):
    job = client.submit(fluid_scene(20.0, 0.5))
    wait_until(lambda: client.get(f"/v1/jobs/{job['id']}").json()["step"] > 0, 120,
               what="the job to step")
    assert [s for _, s in slurm_jobs(cluster, job["id"], all_states=False)] == ["RUNNING"]
    r = client.post(f"/v1/jobs/{job['id']}/cancel")
    assert r.status in (200, 202), r
    done = client.wait_for(job["id"], timeout=60)
    assert done["status"] == "cancelled", done
    wait_until(lambda: not slurm_jobs(cluster, job["id"], all_states=False), 30,
               what="the Slurm job to leave squeue")
    assert [s for _, s in slurm_jobs(cluster, job["id"])] == ["CANCELLED"]



def test_a_job_slurm_holds_pending_is_queued_and_cancels_out_of_slurm(cluster):
    # --hold keeps every job PENDING in Slurm: the API must show it queued, and a cancel must
    # take it out of Slurm's queue as well as ours.
    held = slurm_server(cluster.dir / "data-held", "--slurm-extra", "--hold").start()
    client = held.client()
    try:
        job = client.submit(fluid_scene(0.2, 0.1))
        wait_until(lambda: [s for _, s in slurm_jobs(cluster, job["id"])] == ["PENDING"], 30,
                   what="the Slurm job to be pending")
        time.sleep(1.0)  # a few polls: still queued, never running
        assert client.get(f"/v1/jobs/{job['id']}").json()["status"] == "queued"
        r = client.post(f"/v1/jobs/{job['id']}/cancel")
        assert r.status in (200, 202), r
        assert client.wait_for(job["id"], timeout=30)["status"] == "cancelled"
        wait_until(lambda: not slurm_jobs(cluster, job["id"], all_states=False), 30,
                   what="the pending Slurm job to leave squeue")
        assert client.get(f"/v1/jobs/{job['id']}").json()["attempts"] == 0
    finally:
        client.close()
        held.stop()


def test_four_jobs_with_at_most_two_running(cluster, server, client):
    # The node has room for 8; the server's --slurm-max-running 2 is what holds two back.
    jobs = [client.submit(fluid_scene(0.6, 0.1)) for _ in range(4)]
    ids = [j["id"] for j in jobs]
    most_slurm, most_api = 0, 0
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline:
        states = [s for i in ids for _, s in slurm_jobs(cluster, i, all_states=False)]
        most_slurm = max(most_slurm, sum(s in ("RUNNING", "PENDING") for s in states))
        api = [client.get(f"/v1/jobs/{i}").json()["status"] for i in ids]
        most_api = max(most_api, api.count("running"))
        if all(s in FINAL for s in api):
            break
        time.sleep(0.2)
    final = [client.get(f"/v1/jobs/{i}").json()["status"] for i in ids]
    print(f"most in Slurm at once: {most_slurm}, most running at once: {most_api}")
    assert final == ["succeeded"] * 4, final
    assert most_slurm <= 2 and most_api <= 2
    assert most_api == 2, "the jobs ran one at a time: the cap is not what limited them"


def test_a_job_killed_on_its_node_is_requeued_and_resumes_from_its_checkpoint(
        cluster, server, client):
    scene = fluid_scene(1.5, 0.1)
    ref = client.submit(scene)
    job = client.submit(scene)
    wait_until(lambda: any(r["event"] == "checkpoint" for r in run_log(server, job["id"]))
               and client.get(f"/v1/jobs/{job['id']}").json()["frames"] >= 3, 120,
               what="a checkpoint and three frames")
    (slurm_id, state), = slurm_jobs(cluster, job["id"], all_states=False)
    assert state == "RUNNING"
    before = client.get(f"/v1/jobs/{job['id']}").json()
    # What a node failure does, by hand: SIGKILL to the batch step (the solver: the script
    # execs it) kills it at once, with no checkpoint on the way out (a plain scancel would be
    # a cancel: SIGTERM first); then Slurm requeues the job, and StartTime=now skips Slurm's
    # requeue delay.
    cluster.run("scancel", "--signal=KILL", "--batch", slurm_id)
    wait_until(lambda: [s for _, s in slurm_jobs(cluster, job["id"])] == ["FAILED"], 30,
               what="the kill to land")
    cluster.run("scontrol", "requeue", slurm_id)
    cluster.run("scontrol", "update", f"JobId={slurm_id}", "StartTime=now")
    print(f"killed at step {before['step']} with {before['frames']} frame(s)")

    done = client.wait_for(job["id"], timeout=180)
    lifecycle = [r for r in run_log(server, job["id"]) if r["event"] in ("start", "end")]
    assert done["status"] == "succeeded", (done, lifecycle, server.stderr())
    assert done["attempts"] == 2, done
    starts = [r for r in run_log(server, job["id"]) if r["event"] == "start"]
    assert [s["resumed"] for s in starts] == [False, True], starts
    ends = [r["outcome"] for r in run_log(server, job["id"]) if r["event"] == "end"]
    assert ends == ["finished"], f"the first attempt was stopped, not killed: {ends}"
    assert starts[1]["step"] > 0, "the second attempt started over instead of resuming"
    history, _ = read_sse(server.port, f"/v1/jobs/{job['id']}/events", timeout=30,
                          stop=lambda e: e["event"] == "status" and e["data"]["status"] in FINAL)
    statuses = [e["data"]["status"] for e in history if e["event"] == "status"]
    # running -> queued when Slurm requeued it, running again on the node, then done.
    assert statuses[-3:] == ["queued", "running", "succeeded"], statuses
    assert statuses.count("running") == 2, statuses

    assert client.wait_for(ref["id"], timeout=180)["status"] == "succeeded"
    a, b = frames_of(client, job["id"]), frames_of(client, ref["id"])
    assert [(f["index"], f["step"], f["time"]) for f in a] == \
           [(f["index"], f["step"], f["time"]) for f in b]
    last = len(a) - 1
    fa, fb = frame(client, job["id"], last), frame(client, ref["id"], last)
    assert fa["id"] == fb["id"]
    # Checkpoints are taken where the resumed run repeats the uninterrupted one exactly.
    assert fa["position"] == fb["position"] and fa["velocity"] == fb["velocity"]


def test_a_restarted_server_picks_up_running_and_finished_slurm_jobs(cluster, tmp_path):
    data = cluster.dir / "data-restart"
    first = slurm_server(data).start()
    client = first.client()
    try:
        long_job = client.submit(fluid_scene(1.5, 0.1))
        short_job = client.submit(fluid_scene(0.2, 0.1))
        wait_until(lambda: client.get(f"/v1/jobs/{long_job['id']}").json()["frames"] >= 2 and
                   client.get(f"/v1/jobs/{short_job['id']}").json()["status"] == "running",
                   120, what="both jobs running")
    finally:
        client.close()
        assert first.stop() == 0
    # The jobs run on without the server; the short one ends while it is down.
    wait_until(lambda: [s for _, s in slurm_jobs(cluster, short_job["id"])] == ["COMPLETED"],
               120, what="the short job to end in Slurm")
    assert [s for _, s in slurm_jobs(cluster, long_job["id"])] == ["RUNNING"]

    second = slurm_server(data).start()
    client = second.client()
    try:
        for job, frames in ((short_job, 3), (long_job, 16)):
            done = client.wait_for(job["id"], timeout=180)
            assert done["status"] == "succeeded", (done, second.stderr())
            assert done["attempts"] == 1, "the restart submitted the job again"
            assert [f["index"] for f in frames_of(client, job["id"])] == list(range(frames))
            assert len(slurm_jobs(cluster, job["id"])) == 1
        assert "is Slurm job" in second.stderr()
    finally:
        client.close()
        second.stop()
