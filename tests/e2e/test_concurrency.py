"""Parallel clients: 50 submissions and 500 status reads while two jobs run. Every request is
answered, none with a 5xx, and no SQLite 'database is locked' reaches a client."""
import concurrent.futures
import threading
import time

from e2e_support import Client, tiny_scene, wait_until


def test_50_submissions_and_500_reads_in_parallel(server, client):
    running = [client.submit(tiny_scene(end=2.0), priority=1000) for _ in range(2)]
    wait_until(lambda: all(client.get(f"/v1/jobs/{j['id']}").json()["status"] == "running"
                           for j in running), 30, what="two running jobs")
    local = threading.local()

    def conn():
        if not hasattr(local, "c"):
            local.c = Client(server.port, timeout=60)
        return local.c

    def submit(i):
        r = conn().post("/v1/jobs", {"scene": tiny_scene(), "tags": ["load"], "priority": -10},
                        headers={"Idempotency-Key": f"load-{server.port}-{i}"})
        return r

    def read(i):
        return conn().get(f"/v1/jobs/{running[i % 2]['id']}")

    t0 = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=16) as pool:
        futures = [pool.submit(submit, i) for i in range(50)]
        futures += [pool.submit(read, i) for i in range(500)]
        answers = [f.result(timeout=120) for f in futures]
    took = time.monotonic() - t0
    statuses = [a.status for a in answers]
    print(f"550 requests in {took:.2f} s ({550 / took:.0f}/s); statuses: "
          f"{ {s: statuses.count(s) for s in set(statuses)} }")
    assert statuses[:50] == [201] * 50
    assert statuses[50:] == [200] * 500
    for a in answers:
        assert b"database is locked" not in a.body
    ids = {a.json()["id"] for a in answers[:50]}
    assert len(ids) == 50
    # The two jobs kept running meanwhile.
    for j in running:
        assert client.get(f"/v1/jobs/{j['id']}").json()["status"] == "running"
        client.post(f"/v1/jobs/{j['id']}/cancel")
    for j in running:
        client.wait_for(j["id"], timeout=10)
    # Leave no load behind for the next module's timings.
    for job_id in ids:
        client.post(f"/v1/jobs/{job_id}/cancel")
