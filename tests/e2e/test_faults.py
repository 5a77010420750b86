"""Faults: a job whose files cannot be written fails with a clear error, and the store and
the other jobs' results stay intact."""
import shutil

from e2e_support import Server, tiny_scene


def test_unwritable_job_folder_fails_the_job_and_keeps_the_store(tmp_path):
    data = tmp_path / "data"
    server = Server(data, "--workers", "1").start()
    client = server.client()
    try:
        good = client.submit()
        assert client.wait_for(good["id"])["status"] == "succeeded"
        # Put a file where the job folders go: creating the next job's folder fails.
        moved = tmp_path / "jobs-aside"
        shutil.move(str(data / "jobs"), str(moved))
        (data / "jobs").write_text("not a folder")
        bad = client.submit()
        final = client.wait_for(bad["id"], timeout=30)
        assert final["status"] == "failed", final
        assert final["error"]["type"].endswith(":storage-error"), final["error"]
        assert "job folder" in final["error"]["detail"]
        print("error:", final["error"]["detail"])
        (data / "jobs").unlink()
        shutil.move(str(moved), str(data / "jobs"))
        # The store answers and the earlier result is whole.
        assert client.get(f"/v1/jobs/{good['id']}").json()["status"] == "succeeded"
        r = client.get(f"/v1/jobs/{good['id']}/result")
        assert r.status == 200 and r.body[:4] == b"\x89HDF"
        again = client.submit()
        assert client.wait_for(again["id"])["status"] == "succeeded"
    finally:
        client.close()
        server.stop()


def test_full_disk_fails_the_job_and_keeps_the_store(tmp_path):
    """The result file of a queued job is pointed at /dev/full, where every write fails with
    ENOSPC, as on a full disk."""
    import os
    data = tmp_path / "data"
    server = Server(data, "--workers", "1").start()
    client = server.client()
    try:
        blocker = client.submit(tiny_scene(end=4.0))
        job = client.submit()
        assert client.get(f"/v1/jobs/{job['id']}").json()["status"] == "queued"
        folder = data / "jobs" / job["id"]
        folder.mkdir(parents=True)
        os.symlink("/dev/full", folder / f"{job['id']}.h5")
        client.post(f"/v1/jobs/{blocker['id']}/cancel")
        final = client.wait_for(job["id"], timeout=30)
        assert final["status"] == "failed", final
        assert final["error"]["type"].endswith(":storage-error"), final["error"]
        assert "No space left" in final["error"]["detail"]
        print("error:", final["error"]["type"], final["error"]["detail"])
        assert client.get("/healthz").status == 200
        # The store and the next job are unharmed.
        again = client.submit()
        assert client.wait_for(again["id"])["status"] == "succeeded"
    finally:
        client.close()
        server.stop()
