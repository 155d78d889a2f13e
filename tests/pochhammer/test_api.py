"""Public functions and result objects: bad input first, then behaviour."""

import csv
import json
import math

import numpy as np
import pytest

import pochhammer as ph
from pochhammer._results import CSV_COLUMNS

ROD = ph.PAPER_ROD


@pytest.mark.parametrize("call,name", [
    (lambda: ph.modes_at(ROD, -1.0), "frequencies"),
    (lambda: ph.modes_at(ROD, float("nan")), "frequency"),
    (lambda: ph.dispersion(ROD, []), "frequencies"),
    (lambda: ph.dispersion(ROD, [1e3, -5.0]), "frequencies"),
    (lambda: ph.dispersion(ROD, [[1e3, 2e3]]), "frequencies"),
    (lambda: ph.dispersion(ROD, [1e3], rtol=0.0), "rtol"),
    (lambda: ph.dispersion(ROD, [1e3], rtol=2.0), "rtol"),
    (lambda: ph.dispersion(ROD, [1e3], precision="quad"), "precision"),
    (lambda: ph.dispersion(ROD, [1e3], precision="mpmath", dps=8), "dps"),
    (lambda: ph.phase_velocity(ROD, [1e3], mode=0), "mode"),
    (lambda: ph.group_velocity(ROD, [1e3], mode=1.5), "mode"),
    (lambda: ph.cutoff_frequencies(ROD, 0), "count"),
])
def test_bad_input_raises_naming_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_rod_must_be_a_rod():
    with pytest.raises(TypeError, match="rod"):
        ph.modes_at("steel", 1e3)


def test_modes_at_orders_by_wavenumber_and_keeps_both_backward_roots():
    f_c2 = ph.cutoff_frequencies(ROD, 1)[0]
    m = ph.modes_at(ROD, 0.999 * f_c2)
    assert np.all(np.diff(m.wavenumber) > 0)
    assert m.label.count("L(0,2)") == 2
    vg = m.group_velocity[m.mode == 2]
    assert vg.min() < 0 < vg.max()  # backward-wave root and its forward twin
    assert len(m) == len(m.label) == m.phase_velocity.size


def test_shortcuts_take_the_forward_branch_and_nan_below_cutoff():
    f_c2 = ph.cutoff_frequencies(ROD, 1)[0]
    f = np.array([0.5 * f_c2, 0.999 * f_c2, 1.2 * f_c2])
    vg2 = ph.group_velocity(ROD, f, mode=2)
    assert math.isnan(vg2[0]) and vg2[1] > 0 and vg2[2] > 0
    vp1 = ph.phase_velocity(ROD, f)
    assert np.all(np.isfinite(vp1)) and np.all(vp1 < ROD.c_bar)


def test_zero_frequency_is_the_long_wave_limit():
    m = ph.modes_at(ROD, 0.0)
    assert m.label == ("L(0,1)",)
    assert m.wavenumber[0] == 0.0
    assert m.phase_velocity[0] == pytest.approx(ROD.c_bar, rel=1e-14)
    assert m.group_velocity[0] == pytest.approx(ROD.c_bar, rel=1e-14)


def test_csv_json_round_trip(tmp_path):
    curves = ph.dispersion(ROD, np.linspace(0, 1.2e6, 61))
    n_roots = sum(b.wavenumber.size for b in curves.branches)
    path = curves.to_csv(tmp_path / "c.csv")
    with path.open() as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert len(rows) - 1 == n_roots
    got = {(float(r[0]), r[1], float(r[2])) for r in rows[1:]}
    b2 = curves.branch(2)
    assert (float(b2.frequency[0]), "L(0,2)", float(b2.wavenumber[0])) in got
    data = json.loads(curves.to_json(tmp_path / "c.json").read_text())
    assert [b["mode"] for b in data["branches"]] == [b.label for b in curves.branches]
    assert data["rod"]["poisson_ratio"] == 0.3
    assert sum(len(b["wavenumber_rad_m"]) for b in data["branches"]) == n_roots


def test_branch_lookup_error_lists_modes():
    curves = ph.dispersion(ROD, [100e3])
    with pytest.raises(KeyError, match="modes present"):
        curves.branch(3)


def test_plot_returns_labelled_artists():
    import matplotlib.pyplot as plt

    curves = ph.dispersion(ROD, np.linspace(0, 1.2e6, 41))
    lines = curves.plot()
    # one labelled line per branch and axis (the dashed backward parts carry no label)
    assert sum(line.get_label().startswith("L(0,") for line in lines) == 2 * len(curves.branches)
    fig = plt.gcf()
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["phase velocity (m/s)", "group velocity (m/s)"]
    assert "kHz" in fig.axes[-1].get_xlabel()
    _, ax = plt.subplots()
    curves.plot(ax=ax, quantity="group", x_axis="dimensionless")
    assert "omega" in ax.get_xlabel()
    with pytest.raises(ValueError, match="quantity"):
        curves.plot(quantity="energy")
    plt.close("all")


def test_cutoff_frequencies_are_ascending_and_scale_with_radius():
    f = ph.cutoff_frequencies(ROD, 8)
    assert f.size == 8 and np.all(np.diff(f) > 0)
    f2 = ph.cutoff_frequencies(ROD.scaled(2.0), 8)
    np.testing.assert_allclose(f2, f / 2, rtol=1e-14)


def test_nonconverged_roots_raise_or_are_flagged_never_silent():
    m = ph.modes_at(ROD, 200e3)
    assert m.converged.all()
    assert np.all(m.residual < 1e-13)
