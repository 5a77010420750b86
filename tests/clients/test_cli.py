"""mitralsph-client as installed by the README's venv line, against a real server: output
and exit codes fit for scripts (0 done, 1 job failed or cancelled, 2 usage, 3 server error,
4 unreachable, 5 timeout)."""
import json
import subprocess

from client_support import free_port, plate_scene, tiny_scene


def run(venv, server_port, *args, timeout=180):
    url = f"http://127.0.0.1:{server_port}"
    return subprocess.run([str(venv / "bin" / "mitralsph-client"), "--url", url, *args],
                          capture_output=True, text=True, timeout=timeout)


def test_submit_watch_get_list_fetch(venv, server, tmp_path):
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(tiny_scene()))
    r = run(venv, server.port, "submit", str(scene), "--tag", "cli", "--priority", "1")
    assert r.returncode == 0, r.stderr
    job_id = r.stdout.strip()
    assert len(job_id) == 16

    r = run(venv, server.port, "watch", job_id)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == f"{job_id} succeeded"

    r = run(venv, server.port, "get", job_id)
    assert r.returncode == 0 and json.loads(r.stdout)["status"] == "succeeded"

    r = run(venv, server.port, "list", "--tag", "cli", "--json")
    assert r.returncode == 0 and [j["id"] for j in json.loads(r.stdout)] == [job_id]
    r = run(venv, server.port, "list", "--tag", "cli")
    assert r.returncode == 0 and r.stdout.startswith(job_id) and "succeeded" in r.stdout

    out = tmp_path / "out.h5"
    r = run(venv, server.port, "fetch", job_id, "-o", str(out))
    assert r.returncode == 0 and r.stdout.strip() == str(out)
    assert out.read_bytes()[:8] == b"\x89HDF\r\n\x1a\n"

    # A whole job request in the file works too; --wait returns the job's outcome.
    req = tmp_path / "request.json"
    req.write_text(json.dumps({"scene": tiny_scene()}))
    r = run(venv, server.port, "submit", str(req), "--wait")
    assert r.returncode == 0 and r.stderr.strip().endswith("succeeded"), r.stderr


def test_plot_writes_the_figures(venv, server, tmp_path):
    scene = tmp_path / "plate.json"
    scene.write_text(json.dumps(plate_scene(end=0.05)))
    r = run(venv, server.port, "submit", str(scene), "--wait")
    assert r.returncode == 0, r.stderr
    job_id = r.stdout.strip()
    r = run(venv, server.port, "plot", job_id, "-o", str(tmp_path / "figs"))
    assert r.returncode == 0, r.stderr
    paths = r.stdout.split()
    assert [p.rsplit("-", 1)[1] for p in paths] == ["leaflet.png", "velocity.png", "tip.png",
                                                    "forces.png"]
    for p in paths:
        with open(p, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_exit_codes_of_the_error_paths(venv, server, tmp_path):
    r = run(venv, server.port, "get", "0000000000000000")
    assert r.returncode == 3
    assert "404" in r.stderr and "0000000000000000" in r.stderr

    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"fluid": {"viscosity": -1}}))
    r = run(venv, server.port, "submit", str(bad))
    assert r.returncode == 3 and "/scene/fluid/viscosity" in r.stderr, r.stderr
    assert r.stdout == ""

    r = run(venv, server.port, "submit", str(tmp_path / "missing.json"))
    assert r.returncode == 2 and "cannot read" in r.stderr
    notjson = tmp_path / "x.json"
    notjson.write_text("{nope")
    assert run(venv, server.port, "submit", str(notjson)).returncode == 2
    assert run(venv, server.port, "frobnicate").returncode == 2

    r = run(venv, free_port(), "list")
    assert r.returncode == 4 and "cannot reach" in r.stderr

    long_scene = tmp_path / "long.json"
    long_scene.write_text(json.dumps(tiny_scene(end=50.0, output_interval=1.0)))
    job_id = run(venv, server.port, "submit", str(long_scene)).stdout.strip()
    r = run(venv, server.port, "watch", job_id, "--timeout", "0.5")
    assert r.returncode == 5 and "timed out" in r.stderr
    r = run(venv, server.port, "cancel", job_id)
    assert r.returncode == 0 and r.stdout.startswith(job_id)
    r = run(venv, server.port, "watch", job_id)
    assert r.returncode == 1 and r.stdout.strip() == f"{job_id} cancelled"
    r = run(venv, server.port, "cancel", job_id)
    assert r.returncode == 3 and "409" in r.stderr
