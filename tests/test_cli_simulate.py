"""pochhammer simulate is accurate by default: its far-end velocity is within 1 % of the
peak of the exact continuous-time solution of the same chain (modal superposition of
Duhamel's integral, dem.modal_response), with either integrator's default step."""

import csv

import numpy as np
import pytest

import dem
import pochhammer as ph
from pochhammer.cli import main
from pochhammer.study import model_stiffness
from signals import tone_burst


def _exact_velocity(spacing, frequency, times, kn):
    rod = ph.PAPER_ROD
    scene = dem.study_row(rod, spacing, contact_stiffness=kn, length=1.0)
    n = scene.particles.count
    T = 5 / frequency
    x, wq = np.polynomial.legendre.leggauss(3000)  # the test's own burst quadrature
    tq = 0.5 * T * (x + 1)
    wgt = 0.5 * T * wq * tone_burst(tq, frequency)

    def integrals(om):
        om = np.atleast_1d(om)[None, :]
        return ((wgt[:, None] * np.cos(om * tq[:, None])).sum(0),
                (wgt[:, None] * np.sin(om * tq[:, None])).sum(0), wgt.sum(), (wgt * tq).sum())

    return dem.modal_response(scene, 0, n - 1, times, integrals)[1]


@pytest.mark.parametrize("integrator", ["modal", "verlet"])
@pytest.mark.parametrize("frequency", [60e3, 140e3])
def test_default_step_is_accurate_to_one_percent(tmp_path, integrator, frequency):
    out = tmp_path / "s.csv"
    assert main(["simulate", "--integrator", integrator, "--frequency", str(frequency),
                 "--csv", str(out)]) == 0
    rows = np.array([[float(v) for v in r] for r in list(csv.reader(out.open()))[1:]])
    t, v = rows[:, 0], rows[:, 2]
    after = t > 1.01 * 5 / frequency
    kn, _ = model_stiffness(ph.PAPER_ROD, 1.03, "calibrated", length=1.0, modulus=False)
    ref = _exact_velocity(1.03, frequency, t[after], kn)
    err = np.max(np.abs(v[after] - ref)) / np.max(np.abs(ref))
    assert err < 0.01, (integrator, frequency, err)


def test_half_the_stability_limit_is_not_accurate(tmp_path):
    """Why the default changed: Verlet at half its stability limit is far off."""
    limit = dem.critical_timestep(dem.study_row(ph.PAPER_ROD, 1.03, contact_stiffness=model_stiffness(
        ph.PAPER_ROD, 1.03, "calibrated", length=1.0, modulus=False)[0], length=1.0))
    out = tmp_path / "s.csv"
    assert main(["simulate", "--integrator", "verlet", "--dt", str(0.5 * limit), "--csv", str(out)]) == 0
    rows = np.array([[float(v) for v in r] for r in list(csv.reader(out.open()))[1:]])
    after = rows[:, 0] > 1.01 * 5 / 100e3
    kn, _ = model_stiffness(ph.PAPER_ROD, 1.03, "calibrated", length=1.0, modulus=False)
    ref = _exact_velocity(1.03, 100e3, rows[after, 0], kn)
    assert np.max(np.abs(rows[after, 2] - ref)) / np.max(np.abs(ref)) > 0.5


def test_explicit_contact_stiffness_or_modulus(capsys):
    assert main(["simulate", "--contact-stiffness", "3e9"]) == 0
    assert "K_n = 3e+09 N/m (given)" in capsys.readouterr().out
    assert main(["simulate", "--contact-stiffness", "3e9", "--contact-modulus", "1e11"]) == 2
    assert "not both" in capsys.readouterr().err
