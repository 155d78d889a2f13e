"""The families through the public API: T(0,n) exact, labels, cutoffs, exports, CLI."""

import json
import math

import mpmath
import numpy as np
import pytest

import pochhammer as ph
from pochhammer.cli import main

ROD = ph.Rod(radius=0.01, density=2700.0, youngs_modulus=70e9, poisson_ratio=0.33)


@pytest.mark.parametrize("nu", [-0.9, 0.0, 0.3, 0.49])
def test_torsional_is_exact(nu):
    """Omega^2 = x^2 + j_{2,n-1}^2 with j from mpmath's besseljzero, any nu."""
    rod = ph.Rod(radius=0.02, density=7800.0, youngs_modulus=200e9, poisson_ratio=nu)
    f = np.linspace(0.0, 400e3, 57)
    curves = ph.dispersion(rod, f, family="torsional")
    scale = rod.radius / rod.c_s
    for b in curves.branches:
        w = 2 * math.pi * b.frequency * scale
        x = b.wavenumber * rod.radius
        j = 0.0 if b.mode == 1 else float(mpmath.besseljzero(2, b.mode - 1))
        assert np.allclose(x * x + j * j, w * w, rtol=1e-14, atol=1e-13)
        assert np.allclose(b.group_velocity * b.phase_velocity, rod.c_s ** 2, rtol=1e-13)
        assert b.label == f"T(0,{b.mode})"
    assert curves.branch(1).phase_velocity[0] == pytest.approx(rod.c_s)  # f = 0: rigid twist


def test_torsional_cutoffs_are_j2_zeros():
    f, why = ph.cutoff_frequencies(ROD, 5, family="torsional", with_factors=True)
    j = [5.135622, 8.417244, 11.619841, 14.795952, 17.959819]  # Abramowitz & Stegun 9.5
    assert np.allclose(f * 2 * math.pi * ROD.radius / ROD.c_s, j, atol=1e-6)
    assert set(why) == {"shear"}


def test_longitudinal_cutoff_factors():
    f, why = ph.cutoff_frequencies(ROD, 6, with_factors=True)
    assert np.allclose(f, ph.cutoff_frequencies(ROD, 6))
    from scipy import special
    w = f * 2 * math.pi * ROD.radius / ROD.c_s
    shear = np.array(why) == "shear"
    assert np.allclose(special.j1(w[shear]), 0, atol=1e-12)
    assert "dilatational" in why


@pytest.mark.parametrize("family,order,letter", [("longitudinal", 0, "L"), ("torsional", 0, "T"),
                                                 ("flexural", 1, "F"), ("flexural", 4, "F")])
def test_labels_exports_carry_family_and_order(tmp_path, family, order, letter):
    curves = ph.dispersion(ROD, np.linspace(1e3, 300e3, 30), family=family, order=order)
    assert curves.family == family and curves.order == order
    assert all(b.label.startswith(f"{letter}({order},") for b in curves.branches)
    d = json.loads(curves.to_json(tmp_path / "c.json").read_text())
    assert d["family"] == family and d["order"] == order
    rows = curves.to_csv(tmp_path / "c.csv").read_text().splitlines()
    assert all(f"{letter}({order}," in row for row in rows[1:])
    m = ph.modes_at(ROD, 250e3, family=family, order=order)
    assert m.family == family and m.order == order
    assert all(lab.startswith(f"{letter}({order},") for lab in m.label)


def test_flexural_velocities_and_long_wave_limit():
    # F(1,1) at low frequency: Euler-Bernoulli phase speed sqrt(omega c_0 a / 2) (here
    # k a = 3.5e-3: the next order, about 0.24 (k a)^2, is 3e-6)
    f = 0.5
    vp = ph.phase_velocity(ROD, [f], family="flexural", order=1)[0]
    eb = math.sqrt(2 * math.pi * f * ROD.c_bar * ROD.radius / 2)
    assert vp == pytest.approx(eb, rel=1e-5)
    vg = ph.group_velocity(ROD, [f], family="flexural", order=1)[0]
    assert vg == pytest.approx(2 * eb, rel=1e-5)
    assert ph.modes_at(ROD, 0.0, family="flexural", order=1).phase_velocity[0] == 0.0


@pytest.mark.parametrize("kw,match", [
    (dict(family="torsion"), "family='torsion' must be one of"),
    (dict(family="flexural", order=0), "order=0"),
    (dict(family="torsional", order=2), "order=2"),
    (dict(family="flexural", order=1.5), "order"),
    (dict(family="flexural", order=-1), "order"),
])
def test_bad_family_or_order(kw, match):
    with pytest.raises((ValueError, TypeError), match=match):
        ph.modes_at(ROD, 1e3, **kw)
    with pytest.raises((ValueError, TypeError), match=match):
        ph.dispersion(ROD, [1e3], **kw)


def test_cli_curves_families(tmp_path, capsys):
    assert main(["curves", "--family", "flexural", "--order", "2", "--fmax", "400e3", "--points", "21",
                 "--csv", str(tmp_path / "f.csv")]) == 0
    out = capsys.readouterr().out
    assert "F(2,1)" in out
    assert "zero-group-velocity points: F(2,1) at 230.9" in out
    assert main(["curves", "--family", "flexural", "--points", "5"]) == 0  # order defaults to 1
    assert "F(1,1)" in capsys.readouterr().out
    assert main(["curves", "--family", "torsional", "--order", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "order=1" in err


def test_plot_axes_and_backward_branch_dashed():
    from matplotlib.figure import Figure

    curves = ph.dispersion(ph.PAPER_ROD, np.linspace(225e3, 240e3, 61), family="flexural", order=2)
    fig = Figure()
    lines = curves.plot(fig.subplots(2, 1), x_axis="fd")
    assert any(line.get_linestyle() == "--" for line in lines)  # F(2,1)'s backward part
    assert "MHz" in fig.axes[1].get_xlabel()
    pipe = ph.Pipe(inner_radius=0.04, outer_radius=0.05, density=7850.0, youngs_modulus=200e9,
                   poisson_ratio=0.3)
    fig = Figure()
    ph.dispersion(pipe, np.linspace(0, 400e3, 11), family="torsional").plot(fig.subplots(2, 1), x_axis="fd")
    assert "wall thickness" in fig.axes[1].get_xlabel()
    with pytest.raises(ValueError, match="x_axis"):
        curves.plot(x_axis="wavenumber")


@pytest.mark.parametrize("kw", [dict(order=True, family="flexural"), dict(order="1", family="flexural"),
                                dict(order=None, family="flexural"), dict(family=None),
                                dict(family=["flexural"])])
def test_hostile_family_and_order_are_refused_by_name(kw):
    with pytest.raises((TypeError, ValueError), match="order|family"):
        ph.modes_at(ROD, 1e3, **kw)


def test_hostile_geometry_and_shape_arguments():
    with pytest.raises((TypeError, ValueError), match="inner_radius"):
        ph.Pipe(inner_radius="0.01", outer_radius=0.02, density=1.0, youngs_modulus=1.0,
                poisson_ratio=0.3)
    with pytest.raises(TypeError, match="Rod or pochhammer.Pipe"):
        ph.modes_at("rod", 1e3)
    m = ph.modes_at(ROD, 2e5, family="flexural", order=1)
    for bad in (True, 1.5, -1, "0"):
        with pytest.raises((TypeError, ValueError, IndexError)):
            m.mode_shape(bad)
    with pytest.raises(ValueError, match="r"):
        m.mode_shape(0, [float("nan")])


def test_flexural_mpmath_polish_agrees_and_converges():
    f = np.array([1e2, 5e4, 2.5e5])
    d = ph.dispersion(ROD, f, family="flexural", order=2)
    mp = ph.dispersion(ROD, f, family="flexural", order=2, precision="mpmath", dps=30)
    for a, b in zip(d.branches, mp.branches):
        assert a.label == b.label and b.converged.all()
        assert np.allclose(a.wavenumber, b.wavenumber, rtol=1e-12)
    m1 = ph.modes_at(ROD, 30.0, family="flexural", order=1, precision="mpmath", dps=40)
    assert m1.converged.all() and m1.label == ("F(1,1)",)
