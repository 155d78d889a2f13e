"""A thin pipe's F(m,n) (radius ratio >= THIN_WALL_ETA, traced from the wall's transfer
matrix) against references that share no code with it: the mpmath roots of Gazis's 6x6
written out from the displacement fields (pipe_flex_oracle), the Chebyshev-collocation
eigen solver (counts); Euler-Bernoulli bending and the k = 0 factors (cutoffs) at these
walls are in test_pipe_flexural. Walls from 0.95 to 0.99, where Gazis's double 6x6 cannot
resolve the lowest branches."""

import math

import numpy as np
import pytest
from fixed_k_counts import tracer_and_collocation
from oracles import r_of
from pipe_flex_oracle import mp_root_near, mp_root_near_w

import pochhammer as ph
from pochhammer._pipe_thin import THIN_WALL_ETA, thin_det, thin_root_noise, thin_table
from pochhammer._tracer import solve_roots

#: mpmath digits for the oracle's roots: its 6x6 loses about 20 at eta 0.99 near k = 0
ORACLE_DPS = 60


@pytest.mark.parametrize("nu,eta,m", [(0.3, 0.99, 1), (0.3, 0.99, 2), (0.49, 0.99, 5), (-0.5, 0.97, 10),
                                      (-0.9, 0.97, 1), (0.0, 0.99, 3)])
def test_every_root_equals_the_mpmath_root_of_gazis_determinant(nu, eta, m):
    """Every root at two frequencies, the ring's lowest (F(2,1) from 0.013 at eta 0.99)
    included, against the oracle's 60-digit root next to it: rtol 1e-11 (also passed at
    w = 1.1 and 4.3, and for (0.3, 0.97, 2), (-0.9, 0.99, 2), 2026-12-15)."""
    assert eta >= THIN_WALL_ETA
    r = r_of(nu)
    roots = solve_roots(r, np.array([0.02, 2.5]), order=m, eta=eta)
    assert roots.converged.all()
    assert roots.x.size >= 2 if m <= 2 else roots.x.size >= 1
    for x, w in zip(roots.x, roots.w):
        assert abs(mp_root_near(m, x, w, r, eta, dps=ORACLE_DPS) - x) <= 1e-11 * x, (x, w)


@pytest.mark.parametrize("nu,eta,m", [(0.3, 0.99, 1), (0.3, 0.99, 2), (0.3, 0.97, 5), (-0.5, 0.97, 1)])
def test_counts_at_fixed_k_equal_the_collocation_solver(nu, eta, m):
    """The collocation solver misses no root, but across a wall of 1 % its eigenvalues are
    poorly conditioned (at eta 0.99 they move by 1e-3 to 1e-1 between 60 and 160 points,
    and w^2 carries an absolute error near 1e-5): it gives the counts above w^2 = 1e-3;
    the values, and every root below, are checked against the oracle's mpmath roots."""
    r = r_of(nu)
    for xi, got, ref in tracer_and_collocation(r, eta, m):
        big = got ** 2 > 1e-3
        assert got[big].size == ref[ref ** 2 > 1e-3].size, (xi, got, ref)
        for wi in got[~big] if xi == 6.0 else got:
            assert abs(mp_root_near_w(m, xi, wi, r, eta, dps=ORACLE_DPS) - wi) <= 1e-10 * wi, (xi, wi)


def test_the_resolution_bound_stays_above_the_actual_error():
    """thin_root_noise, which decides which roots go to mpmath, is at least 2x the
    actual error of the double root (against the oracle's mpmath root)."""
    worst = math.inf
    checked = 0
    for nu, eta, m in [(0.3, 0.97, 2), (0.3, 0.99, 1), (0.3, 0.99, 5), (-0.9, 0.95, 1), (0.49, 0.99, 2)]:
        r = r_of(nu)
        tab = thin_table(eta, m)
        for w in (0.05, 0.3, 2.5):
            xs = np.linspace(1e-3, 12.0, 1201)
            d = np.array([thin_det(x, w, r, tab)[0] for x in xs])
            for j in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)[:3]:
                x = 0.5 * (xs[j] + xs[j + 1])
                for _ in range(40):  # Newton in x on the double determinant
                    D, Dx, _ = thin_det(x, w, r, tab)
                    x -= D / Dx
                err = abs(x - mp_root_near(m, x, w, r, eta, dps=ORACLE_DPS)) / x
                checked += 1
                if err > 1e-15:
                    worst = min(worst, thin_root_noise(np.array([x]), np.array([w]), r, tab)[0] / err)
    assert checked >= 15
    assert worst >= 2.0, worst


def test_the_plate_like_branch_at_large_k_is_resolved_in_double(monkeypatch):
    """F(2,1) at eta 0.99 above the ring frequency (phase speed 0.23 c_s, k b 43 to 50):
    its double roots are resolved to rtol (so none is sent to mpmath, where each took 1-2 s)
    and equal the oracle's. With steps of 0.5 rate-lengths the extrapolation's truncation
    put 7e-13 into D there (the spread caught it, and 32 of 542 roots went to mpmath)."""
    import pochhammer._tracer as tracer

    polished = []
    real = tracer._mp_polish
    monkeypatch.setattr(tracer, "_mp_polish", lambda *a, **k: polished.append(a) or real(*a, **k))
    r = r_of(0.3)
    w = np.linspace(8.8, 11.8, 31)
    roots = solve_roots(r, w, order=2, eta=0.99)
    assert roots.converged.all()
    assert not polished, [(a[0], a[1]) for a in polished]
    low = roots.mode == 1
    assert np.all(roots.x[low] > 42.0)
    for i in np.flatnonzero(low)[[0, -1]]:
        x, wi = roots.x[i], roots.w[i]
        assert abs(mp_root_near(2, x, wi, r, 0.99, dps=40) - x) <= 1e-12 * x, (x, wi)


def test_a_thin_pipe_through_the_public_api():
    """A steel tube of 20 mm with a 0.2 mm wall (radius ratio 0.99): F(1,n) and F(2,n)
    curves, their cutoffs, and the curve's lowest F(2,1) root against the oracle."""
    pipe = ph.Pipe(inner_radius=0.0099, outer_radius=0.01, density=7850.0, youngs_modulus=210e9,
                   poisson_ratio=0.3)
    f = np.linspace(0.0, 150e3, 31)
    c = ph.dispersion(pipe, f, family="flexural", order=2)
    n = len(c.branches)
    fc = ph.cutoff_frequencies(pipe, n, family="flexural", order=2)
    assert np.allclose([b.cutoff_hz for b in c.branches], fc, rtol=1e-12)
    b1 = c.branches[0]
    assert b1.label == "F(2,1)"
    cs = math.sqrt(210e9 / (2 * 1.3) / 7850.0)
    x, w = b1.wavenumber[1] * 0.01, 2 * math.pi * b1.frequency[1] * 0.01 / cs
    assert abs(mp_root_near(2, x, w, r_of(0.3), 0.99, dps=ORACLE_DPS) - x) <= 1e-11 * x
    c1 = ph.dispersion(pipe, f, family="flexural", order=1)
    assert c1.branches[0].label == "F(1,1)" and np.isfinite(c1.branches[0].wavenumber[1:]).all()
