"""Root counts against the Chebyshev-collocation eigen solver (pochhammer.bench.collocation),
which shares no code with the tracer and misses no mode: every eigenvalue of the
discretised Navier operator comes out."""

import numpy as np
import pytest
from oracles import r_of

from pochhammer._kview import frequencies_dimensionless
from pochhammer._tracer import solve_roots
from pochhammer.bench.collocation import frequencies, wavenumbers


@pytest.mark.parametrize("nu", [-0.9, 0.0, 0.3, 0.49])
@pytest.mark.parametrize("family,m", [("longitudinal", 0), ("torsional", 0), ("flexural", 1),
                                      ("flexural", 2), ("flexural", 6)])
def test_counts_at_fixed_k(nu, family, m):
    r = r_of(nu)
    x = np.array([0.05, 0.9, 2.7, 6.0])
    q, _, w, _, _, _, _ = frequencies_dimensionless(r, x, 18.0, order=m, torsional=family == "torsional")
    for i, xi in enumerate(x):
        ref = frequencies(m, r, xi, 18.0, 56, family=family)
        got = np.sort(w[q == i])
        assert got.size == ref.size, (nu, family, m, xi, got, ref)
        assert np.allclose(got ** 2, ref ** 2, rtol=1e-8, atol=1e-8)


@pytest.mark.parametrize("nu", [0.0, 0.3])
@pytest.mark.parametrize("family,m", [("longitudinal", 0), ("flexural", 1), ("flexural", 3)])
def test_counts_at_fixed_frequency(nu, family, m):
    r = r_of(nu)
    ws = np.array([0.7, 3.3, 9.5, 16.0])
    roots = solve_roots(r, ws, order=m)
    for i, wi in enumerate(ws):
        ref = wavenumbers(m, r, wi, 56, family=family, x_max=1.6 * wi + 1.0)
        got = np.sort(roots.x[roots.query == i])
        got = got[got > 0]
        assert got.size == ref.size, (nu, m, wi, got, ref)
        assert np.allclose(got, ref, rtol=1e-7)


@pytest.mark.parametrize("m", [1, 3, 10])
def test_flexural_counts_up_to_w100(m):
    """omega a / c_s up to 100: at 50 the solid rod's F(1,n) has 40 real roots."""
    r = r_of(0.3)
    roots = solve_roots(r, np.array([50.0, 100.0]), order=m)
    for i, wi in enumerate((50.0, 100.0)):
        ref = wavenumbers(m, r, wi, 160, x_max=1.6 * wi + 1.0)
        got = np.sort(roots.x[roots.query == i])
        assert got.size == ref.size and np.allclose(got, ref, rtol=1e-7)
    if m == 1:
        assert np.sum(roots.query == 0) == 40
