"""Durability: kill -9 mid-run and restart (the job resumes from its checkpoint and finishes
with nothing lost, the same frames as an uninterrupted run), and SIGTERM (running jobs
checkpoint and go back to the queue)."""
import threading
import time

from e2e_support import Server, read_sse, tiny_scene, wait_until

END = 1.0  # simulated seconds; a few seconds of wall time at 400 particles
OUTPUT = 0.1
ARGS = ("--workers", "1", "--checkpoint-interval-s", "0.3", "--progress-interval-s", "0.1")


def frames_of(client, job_id):
    return client.get(f"/v1/jobs/{job_id}/snapshots").json()["frames"]


def last_frame(client, job_id, index):
    r = client.get(f"/v1/jobs/{job_id}/snapshots/{index}?fields=position,velocity,pressure,id")
    assert r.status == 200, r
    return r.json()


def test_kill_9_then_restart_resumes_from_the_checkpoint(tmp_path):
    data = tmp_path / "data"
    server = Server(data, *ARGS).start()
    client = server.client()
    try:
        job = client.submit(tiny_scene(end=END, output_interval=OUTPUT))
        checkpoint = data / "jobs" / job["id"] / "checkpoint.h5"
        wait_until(lambda: checkpoint.exists() and len(frames_of(client, job["id"])) >= 2, 60,
                   what="a checkpoint and two frames")
        before = client.get(f"/v1/jobs/{job['id']}").json()
        assert before["status"] == "running", before
    finally:
        client.close()
        server.kill()  # SIGKILL: no checkpoint on the way out, no status written
    print(f"killed at step {before['step']}, t = {before['sim_time']:.4f} s, "
          f"{before['frames']} frame(s)")

    server = Server(data, *ARGS).start()
    client = server.client()
    try:
        resumed = client.wait_for(job["id"], timeout=120)
        assert resumed["status"] == "succeeded", resumed
        assert resumed["attempts"] == 2, resumed
        frames = frames_of(client, job["id"])
        expected = int(round(END / OUTPUT)) + 1
        assert [f["index"] for f in frames] == list(range(expected)), frames
        times = [f["time"] for f in frames]
        assert times == sorted(times)
        # The same scene run without interruption gives the same frames.
        ref = client.submit(tiny_scene(end=END, output_interval=OUTPUT))
        assert client.wait_for(ref["id"], timeout=120)["status"] == "succeeded"
        ref_frames = frames_of(client, ref["id"])
        assert [(f["index"], f["step"]) for f in ref_frames] == \
               [(f["index"], f["step"]) for f in frames]
        for a, b in zip(ref_frames, frames):
            assert a["time"] == b["time"]
        a = last_frame(client, job["id"], expected - 1)
        b = last_frame(client, ref["id"], expected - 1)
        assert a["id"] == b["id"]
        worst = max(abs(x - y) for pa, pb in zip(a["position"], b["position"])
                    for x, y in zip(pa, pb))
        print(f"resumed vs uninterrupted, last frame: max |dx| = {worst:.3e} m")
        # Periodic checkpoints are taken at steps that rebuild all derived state, so the resumed
        # run repeats the uninterrupted one bit for bit at the same thread count.
        assert worst == 0.0
        # The result file is whole and downloadable.
        r = client.get(f"/v1/jobs/{job['id']}/result")
        assert r.status == 200 and r.body[:4] == b"\x89HDF"
    finally:
        client.close()
        server.stop()


def test_sigterm_puts_running_jobs_back_in_the_queue(tmp_path):
    data = tmp_path / "data"
    server = Server(data, *ARGS).start()
    client = server.client()
    try:
        job = client.submit(tiny_scene(end=END * 1.2, output_interval=OUTPUT))
        wait_until(lambda: client.get(f"/v1/jobs/{job['id']}").json()["step"] > 0, 60,
                   what="the job to step")
    finally:
        client.close()
    # An open event stream must not hold the shutdown up: it ends.
    stream = {}
    watcher = threading.Thread(target=lambda: stream.update(
        zip(("events", "comments"), read_sse(server.port, f"/v1/jobs/{job['id']}/events",
                                             timeout=60))), daemon=True)
    watcher.start()
    time.sleep(0.3)
    t0 = time.monotonic()
    assert server.stop(timeout=30) == 0
    took = time.monotonic() - t0
    print(f"graceful stop took {took:.2f} s")
    assert took < 5, "the shutdown waited out its grace period: something stayed open"
    watcher.join(5)
    assert not watcher.is_alive(), "the event stream did not end on shutdown"
    assert any(e["event"] == "progress" for e in stream["events"])
    assert (data / "jobs" / job["id"] / "checkpoint.h5").exists(), \
        "a stopped run leaves its checkpoint"

    server = Server(data, *ARGS).start()
    client = server.client()
    try:
        # Queued again, then resumed (not restarted): attempts counts the second start.
        final = client.wait_for(job["id"], timeout=180)
        assert final["status"] == "succeeded", final
        assert final["attempts"] == 2
        frames = frames_of(client, job["id"])
        assert [f["index"] for f in frames] == list(range(int(round(END * 1.2 / OUTPUT)) + 1))
    finally:
        client.close()
        server.stop()
