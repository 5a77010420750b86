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


def running_at_once(client, ids):
    """How many of `ids` the API shows running, from one list request: one read of the store.
    One GET per job reads it once per job, and sees both a job that ended between two reads and
    the job that took its slot running."""
    page = client.get("/v1/jobs?status=running&page_size=100").json()["jobs"]
    return sum(j["id"] in ids for j in page)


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

    # It ran in Slurm, not in the server. (The API says succeeded once the run has written its
    # end, which can be while Slurm still reaps it: COMPLETING.)
    wait_until(lambda: [state for _, state in slurm_jobs(cluster, job["id"])] == ["COMPLETED"], 30,
               what="Slurm to list the job COMPLETED")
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
        most_api = max(most_api, running_at_once(client, ids))
        api = [client.get(f"/v1/jobs/{i}").json()["status"] for i in ids]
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
    time.sleep(1.5)  # a relaunch in the kill's second is refused (see the array task's test)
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


# -- studies: one Slurm job array per study -----------------------------------------------------

def array_tasks(cluster, active_only=False):
    """{array token: [(array job id, task index, state)]} of the study arrays in squeue."""
    argv = ["squeue", "-h", "--me", "--array", "-o", "%F|%K|%j|%T"]
    if not active_only:
        argv.append("--states=all")
    out = {}
    for line in cluster.run(*argv).stdout.split():
        array_id, task, name, state = line.split("|")
        if name.startswith("mitralsph-array-"):
            out.setdefault(name[len("mitralsph-array-"):], []).append((array_id, task, state))
    return out


def task_states(cluster, array_id):
    """{"<array job id>_<task>": state} of one array's tasks in squeue."""
    out = cluster.run("squeue", "-h", "--me", "--array", "--states=all", f"--jobs={array_id}",
                      "-o", "%i|%T").stdout
    return dict(line.split("|") for line in out.split())


def task_outputs(server, job_id):
    """The task outputs in a job's folder: slurm-<array job id>_<task>.out, written by the task
    script from Slurm's own SLURM_ARRAY_* variables after it changed into the job's folder."""
    folder = server.data_dir / "jobs" / job_id
    return sorted(p.name[len("slurm-"):-len(".out")].split("_") for p in folder.glob("slurm-*_*.out"))


def create_study(client, variants):
    r = client.post("/v1/studies", {"base": fluid_scene(0.6, 0.1), "variants": variants})
    assert r.status == 201, r
    return r.json()


def test_a_study_of_four_jobs_is_one_array_with_at_most_two_running(cluster, server, client):
    before = set(array_tasks(cluster))
    t0 = time.monotonic()
    study = create_study(client, [{"/fluid/viscosity": v} for v in (0.001, 0.0015, 0.002, 0.003)])
    ids = [j["id"] for j in study["jobs"]]
    most_slurm, most_api, samples, tokens = 0, 0, 0, set()
    deadline = time.monotonic() + 100
    while time.monotonic() < deadline:
        arrays = {k: v for k, v in array_tasks(cluster).items() if k not in before}
        tokens |= set(arrays)
        running = [t for tasks in arrays.values() for t in tasks if t[2] == "RUNNING"]
        most_slurm = max(most_slurm, len(running))
        most_api = max(most_api, running_at_once(client, ids))
        api = [client.get(f"/v1/jobs/{i}").json()["status"] for i in ids]
        samples += 1
        if all(s in FINAL for s in api):
            break
        time.sleep(0.2)
    took = time.monotonic() - t0
    final = [client.get(f"/v1/jobs/{i}").json()["status"] for i in ids]
    print(f"study of 4 in {took:.1f} s, {samples} samples: most tasks RUNNING in squeue "
          f"{most_slurm}, most jobs running in the API {most_api}")
    assert final == ["succeeded"] * 4, (final, server.stderr()[-2000:])
    # One array: one new array name in squeue, its 4 tasks under one array job id.
    assert len(tokens) == 1, tokens
    tasks = array_tasks(cluster)[tokens.pop()]
    assert sorted(t[1] for t in tasks) == ["0", "1", "2", "3"], tasks
    assert len({t[0] for t in tasks}) == 1, tasks
    assert {t[2] for t in tasks} == {"COMPLETED"}, tasks
    # Each job ran as a task of that array, in its own folder.
    outputs = [task_outputs(server, i) for i in ids]
    assert all(len(o) == 1 for o in outputs), outputs
    assert {o[0][0] for o in outputs} == {tasks[0][0]}
    assert sorted(o[0][1] for o in outputs) == ["0", "1", "2", "3"], outputs
    assert "is Slurm job array" in server.stderr()
    assert most_slurm <= 2 and most_api <= 2
    assert most_slurm == 2, "the tasks ran one at a time: the array's limit is not what held them"


def test_a_cancelled_task_leaves_the_rest_of_its_study_to_finish(cluster, server, client):
    # Task 0 runs long and is cancelled while task 1 runs beside it; task 2 waits for a slot.
    study = create_study(client, [{"/time/end": 20.0}, {"/time/end": 1.5}, {"/time/end": 0.6}])
    long_job, beside, waiting = [j["id"] for j in study["jobs"]]
    wait_until(lambda: all(client.get(f"/v1/jobs/{i}").json()["step"] > 0
                           for i in (long_job, beside)), 60, what="two tasks stepping")
    assert client.get(f"/v1/jobs/{waiting}").json()["status"] == "queued"
    r = client.post(f"/v1/jobs/{long_job}/cancel")
    assert r.status in (200, 202), r
    assert client.wait_for(long_job, timeout=60)["status"] == "cancelled"
    # Slurm cancelled that task only.
    # (CI once found none: the study's first job had gone to Slurm alone, as a single job.)
    outputs = task_outputs(server, long_job)
    folder = server.data_dir / "jobs" / long_job
    assert len(outputs) == 1, (outputs, sorted(p.name for p in folder.iterdir()),
                               server.stderr()[-3000:])
    (array_id, task), = outputs
    state = task_states(cluster, array_id)
    assert state[f"{array_id}_{task}"] == "CANCELLED", state
    assert state[f"{array_id}_1"] in ("RUNNING", "COMPLETED"), state
    for job_id in (beside, waiting):
        done = client.wait_for(job_id, timeout=90)
        assert done["status"] == "succeeded", (done, server.stderr()[-2000:])
    assert [o[0] for o in task_outputs(server, waiting)] == [array_id]


def test_cancelling_a_study_cancels_its_remaining_tasks(cluster, server, client):
    study = create_study(client, [{"/time/end": 20.0 + k} for k in range(4)])
    ids = [j["id"] for j in study["jobs"]]
    wait_until(lambda: [client.get(f"/v1/jobs/{i}").json()["status"] for i in ids].count(
        "running") == 2, 60, what="two tasks running")
    r = client.post(f"/v1/studies/{study['id']}/cancel")
    assert r.status in (200, 202), r
    done = [client.wait_for(i, timeout=60) for i in ids]
    assert [d["status"] for d in done] == ["cancelled"] * 4, done
    assert sorted(d["attempts"] for d in done) == [0, 0, 1, 1], done
    # Nothing of the array is left to run in Slurm.
    wait_until(lambda: not any(t[2] in ("RUNNING", "PENDING")
                               for tasks in array_tasks(cluster).values() for t in tasks),
               30, what="the array's tasks to leave Slurm's queue")


def test_a_task_killed_on_its_node_is_requeued_and_resumes_from_its_checkpoint(
        cluster, server, client):
    # Two variants with the same values: the task that is killed and the one that is not
    # must end with the same frames.
    same = fluid_scene(1.5, 0.1)["fluid"]["viscosity"]
    r = client.post("/v1/studies", {"base": fluid_scene(1.5, 0.1),
                                    "variants": [{"/fluid/viscosity": same}] * 2})
    assert r.status == 201, r
    job, ref = [j["id"] for j in r.json()["jobs"]]
    wait_until(lambda: any(e["event"] == "checkpoint" for e in run_log(server, job))
               and client.get(f"/v1/jobs/{job}").json()["frames"] >= 3, 120,
               what="a checkpoint and three frames")
    (array_id, task), = task_outputs(server, job)
    slurm_id = f"{array_id}_{task}"
    assert task_states(cluster, array_id)[slurm_id] == "RUNNING"
    cluster.run("scancel", "--signal=KILL", "--batch", slurm_id)
    wait_until(lambda: task_states(cluster, array_id).get(slurm_id) == "FAILED", 30,
               what="the kill to land")
    cluster.run("scontrol", "requeue", slurm_id)
    # The kill revoked the run's credential; slurmd refuses a relaunch whose new credential is
    # dated within the same second ("Job credential revoked", the task ends FAILED without
    # running). Slurm's own requeue delay avoids that; skipping it, wait out the second.
    time.sleep(1.5)
    cluster.run("scontrol", "update", f"JobId={slurm_id}", "StartTime=now")

    done = client.wait_for(job, timeout=180)
    assert done["status"] == "succeeded", (done["error"], run_log(server, job)[-3:],
                                           server.stderr()[-2000:])
    assert done["attempts"] == 2, done
    starts = [e for e in run_log(server, job) if e["event"] == "start"]
    assert [s["resumed"] for s in starts] == [False, True], starts
    assert starts[1]["step"] > 0, "the second attempt started over instead of resuming"
    assert [e["outcome"] for e in run_log(server, job) if e["event"] == "end"] == ["finished"]
    # Requeued as the same task of the same array, not submitted again.
    assert task_outputs(server, job) == [[array_id, task]]
    assert client.wait_for(ref, timeout=180)["status"] == "succeeded"
    a, b = frames_of(client, job), frames_of(client, ref)
    assert [(f["index"], f["step"]) for f in a] == [(f["index"], f["step"]) for f in b]
    fa, fb = frame(client, job, len(a) - 1), frame(client, ref, len(b) - 1)
    assert fa["position"] == fb["position"] and fa["velocity"] == fb["velocity"]


def test_a_restarted_server_maps_a_studys_tasks_back_to_their_jobs(cluster):
    data = cluster.dir / "data-array-restart"
    first = slurm_server(data).start()
    client = first.client()
    try:
        study = create_study(client, [{"/time/end": 1.5}, {"/time/end": 0.2}])
        long_job, short_job = [j["id"] for j in study["jobs"]]
        wait_until(lambda: client.get(f"/v1/jobs/{long_job}").json()["frames"] >= 2 and
                   client.get(f"/v1/jobs/{short_job}").json()["status"] == "running",
                   120, what="both tasks running")
    finally:
        client.close()
        assert first.stop() == 0
    (array_id, short_task), = task_outputs(first, short_job)
    wait_until(lambda: task_states(cluster, array_id).get(f"{array_id}_{short_task}")
               == "COMPLETED", 120, what="the short task to end in Slurm")

    second = slurm_server(data).start()
    client = second.client()
    try:
        for job_id, frames in ((short_job, 3), (long_job, 16)):
            done = client.wait_for(job_id, timeout=180)
            assert done["status"] == "succeeded", (done, second.stderr()[-2000:])
            assert done["attempts"] == 1, "the restart submitted the job again"
            assert [f["index"] for f in frames_of(client, job_id)] == list(range(frames))
            assert [o[0] for o in task_outputs(second, job_id)] == [array_id]
        assert f"is Slurm job {array_id}_" in second.stderr()
    finally:
        client.close()
        second.stop()
