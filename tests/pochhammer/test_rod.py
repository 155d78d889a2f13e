import dataclasses
import math

import mpmath
import pytest

from pochhammer import PAPER_ROD, Rod


@pytest.mark.parametrize("field,value,allowed", [
    ("radius", 0.0, "> 0"), ("radius", -1e-3, "> 0"), ("radius", float("nan"), "finite"),
    ("density", 0, "> 0"), ("youngs_modulus", -2e11, "> 0"),
    ("youngs_modulus", float("inf"), "finite"),
    ("poisson_ratio", 0.5, "< 0.5"), ("poisson_ratio", -1.0, "-1.0 <"),
    ("poisson_ratio", "abc", "finite"),
])
def test_bad_input_names_parameter_value_and_rule(field, value, allowed):
    kw = dict(radius=5e-3, density=7800.0, youngs_modulus=2e11, poisson_ratio=0.3)
    kw[field] = value
    with pytest.raises(ValueError) as e:
        Rod(**kw)
    msg = str(e.value)
    assert field in msg and (repr(value) in msg or str(value) in msg)
    assert allowed in msg


def test_from_speeds_rejects_impossible_speed_ratio():
    with pytest.raises(ValueError, match="c_p"):
        Rod.from_speeds(radius=1e-3, density=1000.0, c_p=1000.0, c_s=1000.0)


def test_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        PAPER_ROD.radius = 1.0


def test_paper_rod_is_the_study_rod():
    assert PAPER_ROD.radius == pytest.approx(10.2e-3 / 2, rel=1e-15)
    assert (PAPER_ROD.density, PAPER_ROD.youngs_modulus, PAPER_ROD.poisson_ratio) == (
        7850.66, 208.72e9, 0.3)


def test_bulk_speeds_satisfy_lame_relations():
    rod = PAPER_ROD
    G = rod.density * rod.c_s ** 2
    lam = rod.density * rod.c_p ** 2 - 2 * G
    # E and nu recovered from the Lame constants
    assert G * (3 * lam + 2 * G) / (lam + G) == pytest.approx(rod.youngs_modulus, rel=1e-14)
    assert lam / (2 * (lam + G)) == pytest.approx(rod.poisson_ratio, rel=1e-14)
    assert rod.c_bar == pytest.approx(math.sqrt(rod.youngs_modulus / rod.density), rel=1e-15)


@pytest.mark.parametrize("nu", [-0.5, 0.0, 0.25, 0.3, 0.45, 0.499])
def test_from_speeds_round_trip(nu):
    rod = Rod(radius=2e-3, density=2700.0, youngs_modulus=70e9, poisson_ratio=nu)
    back = Rod.from_speeds(radius=rod.radius, density=rod.density, c_p=rod.c_p, c_s=rod.c_s)
    assert back.youngs_modulus == pytest.approx(rod.youngs_modulus, rel=1e-13)
    assert back.poisson_ratio == pytest.approx(nu, abs=1e-13)


@pytest.mark.parametrize("nu", [0.0, 0.1, 0.25, 0.3, 0.4, 0.499])
def test_rayleigh_speed_solves_rayleigh_equation_in_mpmath(nu):
    rod = Rod(radius=1e-3, density=1000.0, youngs_modulus=1e9, poisson_ratio=nu)
    with mpmath.workdps(40):
        xi = mpmath.mpf(rod.c_rayleigh) / mpmath.mpf(rod.c_s)
        k2 = (mpmath.mpf(rod.c_s) / mpmath.mpf(rod.c_p)) ** 2
        lhs = (2 - xi ** 2) ** 2
        rhs = 4 * mpmath.sqrt(1 - xi ** 2 * k2) * mpmath.sqrt(1 - xi ** 2)
        assert abs(lhs - rhs) < 1e-14
    # Viktorov's approximation (0.87 + 1.12 nu)/(1 + nu) is good to about 0.5 %
    approx = (0.87 + 1.12 * nu) / (1 + nu)
    assert rod.c_rayleigh / rod.c_s == pytest.approx(approx, rel=6e-3)
