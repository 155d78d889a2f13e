"""The command line as a user meets it (run as a subprocess)."""

import csv
import json
import subprocess
import sys

import pytest


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "pochhammer", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=600)


@pytest.mark.parametrize("args,name", [
    (["curves", "--radius", "-1"], "radius"),
    (["curves", "--poisson-ratio", "0.7"], "poisson_ratio"),
    (["curves", "--points", "0"], "--points"),
    (["curves", "--fmin", "5", "--fmax", "1"], "--fmin"),
    (["curves", "--frequencies", "1e3,-2"], "frequencies"),
    (["curves", "--frequencies", "abc"], "--frequencies"),
    (["curves", "--rtol", "0"], "rtol"),
    (["curves", "--density", "nan"], "density"),
    (["nonsense"], "invalid choice"),
    ([], "required"),
])
def test_bad_input_is_one_line_and_status_2(args, name):
    p = run(*args)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], p.stderr
    assert "Traceback" not in p.stderr


def test_curves_writes_csv_json_and_plot(tmp_path):
    p = run("curves", "--fmax", "600e3", "--points", "31", "--csv", "c.csv", "--json", "c.json",
            "--plot", "c.png", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "L(0,1)" in p.stdout and "L(0,2)" in p.stdout
    with (tmp_path / "c.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["frequency_hz", "mode", "wavenumber_rad_m", "phase_velocity_m_s",
                       "group_velocity_m_s"]
    assert len(rows) > 31
    assert json.loads((tmp_path / "c.json").read_text())["branches"][0]["mode"] == "L(0,1)"
    assert (tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG"


def test_explicit_frequencies_and_help():
    p = run("curves", "--frequencies", "50e3,100e3,150e3")
    assert p.returncode == 0 and "3 frequencies" in p.stdout
    h = run("curves", "--help")
    assert h.returncode == 0 and "--youngs-modulus" in h.stdout and "--plot" in h.stdout


def test_simulate_writes_the_far_end_signal(tmp_path):
    p = run("simulate", "--spacing", "1.15", "--stiffness", "published", "--duration", "3e-4",
            "--csv", "s.csv", "--plot", "s.png", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "axial-linear" in p.stdout
    with (tmp_path / "s.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["time_s", "displacement_m", "velocity_m_s"]
    assert float(rows[1][0]) == 0.0 and len(rows) > 100
    assert (tmp_path / "s.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("args,name", [
    (["simulate", "--spacing", "1.1", "--stiffness", "published"], "--spacing"),
    (["simulate", "--dt", "1e-5"], "dt"),
    (["simulate", "--spacing", "2.5"], "spacing_over_radius"),
    (["simulate", "--frequency", "0"], "--frequency"),
    (["simulate", "--duration", "-1"], "duration"),
])
def test_simulate_bad_input_is_one_line_and_status_2(args, name):
    p = run(*args)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], p.stderr


@pytest.mark.parametrize("args,name", [
    (["reproduce", "--spacings", "1.1"], "published"),
    (["reproduce", "--spacings", "x"], "--spacings"),
    (["reproduce", "--frequencies", "-5"], "frequencies"),
    (["reproduce", "--stiffness", "guessed"], "--stiffness"),
])
def test_reproduce_bad_input_is_one_line_and_status_2(args, name, tmp_path):
    p = run(*args, "--out", str(tmp_path / "o"))
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], p.stderr
    assert not (tmp_path / "o").exists()  # nothing written on bad input


def test_reproduce_short_run_writes_its_outputs(tmp_path):
    p = run("reproduce", "--spacings", "1.03", "--frequencies", "80e3,120e3", "--no-search",
            "--out", "o", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "RSS" in p.stdout and "best published" in p.stdout
    assert (tmp_path / "o" / "study.json").exists() and (tmp_path / "o" / "rss.csv").exists()


def test_a_reader_that_stops_early_gets_no_error_message():
    """`pochhammer curves | head -1`: the first line, and nothing on stderr (it used to
    print "error: [Errno 32] Broken pipe" and exit 2, as if the input were wrong)."""
    import subprocess
    import sys

    p = subprocess.run(f"{sys.executable} -m pochhammer curves --points 2000 | head -1", shell=True,
                       capture_output=True, text=True, timeout=120)
    assert p.stdout.startswith("rod:") and p.stdout.count("\n") == 1
    assert p.stderr == ""
