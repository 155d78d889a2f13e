"""L(0,n) and F(m,n) roots of a solid rod next to a cutoff, resolved on the k = 0 value
plus X times the mean slope (pochhammer._cutoff_local: for L(0,n) the k = 0 value from
Taylor series about its factors' zeros, for F(m,n) once in mpmath), against independent
mpmath oracles (Eq. (1) in complex mpmath, oracles.root_mp; the flexural determinant
built from the potentials, flex_oracle) and mpmath's own Bessel functions."""

from fractions import Fraction
import math

import mpmath
import numpy as np
import pytest
from flex_oracle import root_near as flex_root
from oracles import r_of, root_mp
from spies import count_mp_evaluations

import pochhammer as ph
import pochhammer._tracer as tracer
from pochhammer import _cutoff_local as L
from pochhammer._tracer import cutoffs_dimensionless, solve_roots

RTOL = 1e-12


def _oracle(x0, w, r):
    """The oracle's root next to x0 (more digits where x is tiny: its own check is
    relative to x)."""
    for dps in (60, 90, 130):
        try:
            return float(root_mp(x0, w, r, dps=dps))
        except ValueError:
            continue
    raise AssertionError(f"oracle did not converge at x0={x0!r}, w={w!r}, r={r!r}")


def test_two_prod_is_exact():
    rng = np.random.default_rng(3)
    for a, b in rng.uniform(-1e3, 1e3, size=(200, 2)):
        p, e = L._two_prod(a, b)
        assert Fraction(p) + Fraction(e) == Fraction(a) * Fraction(b)


@pytest.mark.parametrize("n", [1, 2, 7, 40])
def test_shear_taylor_is_j1_over_s(n):
    j = float(mpmath.besseljzero(1, n))
    z0 = j * j
    c = L.shear_taylor(z0)
    for ds in (-0.5, -1e-3, 1e-9, 0.2, 0.5):
        s = j + ds
        delta = s * s - z0
        got = sum(ck * delta ** k for k, ck in enumerate(c))
        with mpmath.workdps(40):
            ref = mpmath.besselj(1, mpmath.sqrt(mpmath.mpf(z0) + mpmath.mpf(delta))) / mpmath.sqrt(
                mpmath.mpf(z0) + mpmath.mpf(delta))
            assert abs(got - ref) <= 1e-15 * abs(ref) + 1e-17 * abs(c[1] * delta), (n, ds, got, ref)


@pytest.mark.parametrize("nu", [0.3, -0.8, 0.49])
def test_dilatational_taylor_is_its_factor(nu):
    r = r_of(nu)
    p_zeros = tracer._dilatational_zeros_p(r, 64.0)
    for p in p_zeros[[0, p_zeros.size // 2, -1]]:
        z0 = float(p * p)
        c = L.dilatational_taylor(r, z0)
        for dp in (-0.4, 1e-8, 0.5):
            z = mpmath.mpf(z0) + (mpmath.mpf(p + dp) ** 2 - z0)
            delta = float(z - z0)
            got = sum(ck * delta ** k for k, ck in enumerate(c))
            with mpmath.workdps(40):
                s = mpmath.sqrt(mpmath.mpf(z0) + mpmath.mpf(delta))
                ref = 2 * mpmath.mpf(r) * mpmath.besselj(1, s) / s - mpmath.besselj(0, s)
            assert abs(got - ref) <= 1e-15 * abs(ref) + 1e-17 * abs(c[1] * delta), (nu, p, dp, got, ref)


@pytest.mark.parametrize("nu", [0.3, -0.5, 0.45, -0.9])
def test_roots_next_to_cutoffs_meet_rtol_without_mpmath(monkeypatch, nu):
    r = r_of(nu)
    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    tested = 0
    for wc in cutoffs_dimensionless(r, 60.0):
        for d in (1e-9, 1e-6, 1e-3):
            w = wc * (1 + d)
            roots = solve_roots(r, np.array([w]), rtol=RTOL)
            i = int(np.argmin(roots.x))
            x = float(roots.x[i])
            if x > 0.05 * w:  # this cutoff's branch leaves k = 0 backwards: no root next to it
                continue
            assert roots.converged[i]
            ref = _oracle(x, w, r)
            assert abs(x - ref) <= RTOL * ref, (nu, wc, d, x, ref)
            tested += 1
    assert tested >= 30
    # every one of them was resolved in double precision (the bound met rtol)
    assert len(calls) <= tested // 20, calls


def test_w2_needs_no_mpmath(monkeypatch):
    """The benchmark's W2 (nu = 0.3, 1000 frequencies to w = 20): the roots the bracket
    as it stands does not resolve to 1e-12 are all resolved here, and equal the oracle's."""
    r = r_of(0.3)
    w = np.linspace(0.01, 20.0, 1000)
    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    roots = solve_roots(r, w, rtol=RTOL)
    assert not calls
    assert roots.converged.all()
    wq = w[roots.query]
    cut = cutoffs_dimensionless(r, 21.0)
    near = [i for i in range(roots.x.size)
            if np.min(np.abs(wq[i] / cut - 1.0)) < 2e-3 and roots.x[i] < 0.05 * wq[i]]
    assert len(near) >= 6
    for i in near:
        ref = _oracle(float(roots.x[i]), float(wq[i]), r)
        assert abs(roots.x[i] - ref) <= RTOL * ref, (wq[i], roots.x[i], ref)


@pytest.mark.slow
def test_bound_is_three_times_the_error():
    """LOCAL_ULPS's calibration, on cases apart from it: nu from -0.9 to 0.49, cutoffs up to
    w = 200, w / w_c - 1 from +-1e-10 to 3e-2 (k a up to LOCAL_MAX_X_RATIO w); every error is at
    most a third of the bound."""
    rng = np.random.default_rng(2026)
    worst, n = 0.0, 0
    while n < 60:
        nu = float(rng.uniform(-0.9, 0.49))
        r = r_of(nu)
        cuts = cutoffs_dimensionless(r, 200.0)
        wc = float(rng.choice(cuts))
        w = wc * (1 + 10 ** rng.uniform(-10, -1.5) * rng.choice([1, 1, 1, -1]))
        _, tab = tracer._trace(r, w * 1.01, rtol=RTOL)
        zeros = tracer._dilatational_zeros_p(r, 512.0)
        roots = solve_roots(r, np.array([w]), rtol=RTOL)
        for x0 in roots.x[(roots.x > 0) & (roots.x <= L.LOCAL_MAX_X_RATIO * w)]:
            start = float(x0) * (1 + 1e-10 * rng.standard_normal())
            x, _, _, bound, ok = L.local_root(r, tab, start, w, RTOL, 30, zeros)
            assert ok, (nu, w, x0)
            ref = _oracle(float(x0), w, r)
            err = abs(x - ref) / ref
            assert err <= bound / 3.0, (nu, wc, w, x, err, bound)
            worst = max(worst, err / bound)
            n += 1
    assert worst > 0.0  # (errors do occur: the bound is not vacuous)


def _flex_oracle(m, x0, w, r):
    """flex_oracle.root_near, with more digits where x is tiny (its construction cancels
    as x^m there)."""
    for dps in (50, 90, 140):
        try:
            return float(flex_root(m, x0, w, r, dps=dps))
        except AssertionError:
            continue
    raise AssertionError(f"flexural oracle failed at m={m}, x0={x0!r}, w={w!r}, r={r!r}")


def _flexural_cutoffs(r, m, count):
    rod = ph.Rod.from_speeds(radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)
    return ph.cutoff_frequencies(rod, count, family="flexural", order=m) * 2 * math.pi


# (nu = -0.5 with m = 2, whose first two cutoffs nearly coincide, is left to
# test_near_cutoff_resolution: there the bound is 1e-11, 500x the errors, and sends most
# roots to mpmath)
@pytest.mark.parametrize("m, nu", [(1, 0.3), (2, 0.1), (5, 0.45), (3, -0.9)])
def test_fmn_roots_next_to_cutoffs_meet_rtol_mostly_without_a_polish(monkeypatch, m, nu):
    r = r_of(nu)
    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    tested = 0
    for wc in _flexural_cutoffs(r, m, 6):
        for d in (1e-9, 1e-6, 1e-3):
            w = wc * (1 + d)
            roots = solve_roots(r, np.array([w]), rtol=RTOL, order=m)
            i = int(np.argmin(roots.x))
            x = float(roots.x[i])
            if x > 0.05 * w:
                continue
            assert roots.converged[i]
            ref = _flex_oracle(m, x, w, r)
            assert abs(x - ref) <= RTOL * ref, (m, nu, wc, d, x, ref)
            tested += 1
    assert tested >= 9
    assert len(calls) <= tested // 3, calls


def test_w3_needs_no_mpmath(monkeypatch):
    """The benchmark's W3 (F(1,n), nu = 0.3, 1000 frequencies to w = 20)."""
    r = r_of(0.3)
    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    roots = solve_roots(r, np.linspace(0.01, 20.0, 1000), rtol=RTOL, order=1)
    assert not calls
    assert roots.converged.all()


@pytest.mark.slow
def test_flexural_bound_is_three_times_the_error():
    """LOCAL_F_ULPS's calibration, on cases apart from it (m = 1, 2, 4, 7; nu from -0.9
    to 0.49; cutoffs below w = 40; w / w_c - 1 from +-1e-10 to 3e-2)."""
    rng = np.random.default_rng(1226)
    n = 0
    while n < 40:
        nu = float(rng.uniform(-0.9, 0.49))
        r = r_of(nu)
        m = int(rng.choice([1, 2, 4, 7]))
        cuts = _flexural_cutoffs(r, m, 8)
        cuts = cuts[cuts < 40.0]
        if not cuts.size:
            continue
        wc = float(rng.choice(cuts))
        w = wc * (1 + 10 ** rng.uniform(-10, -1.5) * rng.choice([1, 1, 1, -1]))
        tab = tracer._table(r, 0.0, m, 1.5 * w + 5.0)
        roots = solve_roots(r, np.array([w]), rtol=RTOL, order=m)
        for x0 in roots.x[(roots.x > 0) & (roots.x <= L.LOCAL_MAX_X_RATIO * w)]:
            start = float(x0) * (1 + 1e-10 * rng.standard_normal())
            x, _, _, bound, ok = L.local_root(r, tab, start, w, RTOL, 30, np.empty(0), order=m)
            assert ok, (m, nu, w, x0)
            ref = _flex_oracle(m, float(x0), w, r)
            err = abs(x - ref) / ref
            assert err <= bound / 3.0, (m, nu, wc, w, x, err, bound)
            n += 1


def test_refuses_roots_beyond_its_calibrated_range():
    """A root with k a above LOCAL_MAX_X_RATIO * omega a / c_s is not solved here (the
    bounds were calibrated next to cutoffs only): local_root says so, the caller goes to
    mpmath."""
    r = r_of(0.3)
    w = 10.0
    roots = solve_roots(r, np.array([w]), rtol=RTOL)
    tab = tracer._table(r, 0.0, 0, 1.5 * w + 5.0)
    x0 = float(roots.x[np.argmax(roots.x)])  # L(0,1): k a about w / 0.93
    assert x0 > L.LOCAL_MAX_X_RATIO * w
    *_, ok = L.local_root(r, tab, x0, w, RTOL, 30, tracer._dilatational_zeros_p(r, 64.0))
    assert not ok
