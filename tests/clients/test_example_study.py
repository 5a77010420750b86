"""The example study script, run as a user would (the venv's python) against a real server:
with its own defaults (the paper's leaflet in the pulsed channel at the test resolution, over
the start of the opening phase), and on the solid-only plate, whose opening against G has a
clear reference (a linear cantilever's sag falls tenfold over a decade of G)."""
import json
import subprocess

from client_support import SOURCE_DIR, plate_scene

SCRIPT = SOURCE_DIR / "clients" / "python" / "examples" / "shear_modulus_study.py"


def run_script(venv, server, out, *args):
    """Runs the script with the venv's python; returns its printed G values and angles."""
    r = subprocess.run([str(venv / "bin" / "python"), str(SCRIPT),
                        "--url", f"http://127.0.0.1:{server.port}", *args, "-o", str(out)],
                       capture_output=True, text=True, timeout=600)
    print(r.stdout, r.stderr)
    assert r.returncode == 0, r.stderr
    lines = [l for l in r.stdout.splitlines() if l.startswith("G =")]
    g = [float(l.split()[2]) for l in lines]
    angle = [float(l.split("=")[2].split()[0]) for l in lines]
    return g, angle


def test_shear_modulus_study_plots_opening_against_g(venv, server, tmp_path):
    base = tmp_path / "plate.json"
    base.write_text(json.dumps(plate_scene(end=0.2)))
    out = tmp_path / "opening.png"
    g, angle = run_script(venv, server, out, "--base", str(base), "--end", "0", "--dx", "0",
                          "--solid-dx", "0", "--g-min", "3e5", "--g-max", "3e6", "--points", "3")
    assert len(g) == 3
    # Printed with 4 significant digits: a decade in log-spaced steps.
    for got, want in zip(g, (3e5, 3e5 * 10 ** 0.5, 3e6)):
        assert abs(got - want) <= 5e-4 * want
    # A stiffer plate opens less, and by much: over a decade of G, the sag of a linear
    # cantilever under a fixed load falls tenfold; the run must show most of that (> 4x).
    assert angle[0] > angle[1] > angle[2] > 0
    assert angle[0] / angle[2] > 4
    assert out.stat().st_size > 5000
    table = (tmp_path / "opening.csv").read_text().splitlines()
    assert table[0].startswith("id,status,/bodies/0/material/shear_modulus,wall_s,")
    assert len(table) == 4 and all(",succeeded," in row for row in table[1:])


def test_the_default_study_runs_the_leaflet_in_the_flow(venv, server, tmp_path):
    # As a new user runs it, only shortened (0.03 s of the opening phase, 3 values of G) to
    # keep the suite short: every job must succeed, the leaflet must open at every G (the
    # inlet flow is positive), and the table and the plot must be written.
    out = tmp_path / "opening.png"
    g, angle = run_script(venv, server, out, "--end", "0.03", "--points", "3")
    assert len(g) == 3
    assert all(a > 0 for a in angle), angle
    assert out.stat().st_size > 5000
    table = (tmp_path / "opening.csv").read_text().splitlines()
    assert len(table) == 4 and all(",succeeded," in row for row in table[1:])
