"""A property-based fuzz of modes_at against the mpmath oracle of mp_oracle.py (written
apart from the tracer): random Poisson ratios over the whole range and random
frequencies, a fixed seed in CI (tests/conftest.py) and a bounded budget.

Every root the tracer returns must be a root of Eq. (1) in mpmath (a sign change within
its conditioning); every root the oracle finds must be among the tracer's.
"""

import math

import mpmath
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from mp_oracle import roots_at_w
from oracles import _real_eq1

import pochhammer as ph

EPS = np.finfo(float).eps


def _is_mp_root(x, w, r, slope):
    """A sign change of Eq. (1) in mpmath across x, as wide as the root's conditioning."""
    kappa = abs(w / (x * slope)) if slope != 0 else 1e12
    delta = max(1e-10, 64 * EPS * kappa) * x
    with mpmath.workdps(40):
        lo = _real_eq1(mpmath.mpf(x) - delta, mpmath.mpf(w), mpmath.mpf(r))
        hi = _real_eq1(mpmath.mpf(x) + delta, mpmath.mpf(w), mpmath.mpf(r))
    return mpmath.sign(lo) != mpmath.sign(hi)


@settings(max_examples=30, deadline=None)
@given(nu=st.floats(-0.99, 0.499), w=st.floats(0.05, 40.0))
def test_modes_at_against_mpmath(nu, w):
    rod = ph.Rod(radius=1.0, density=1.0, youngs_modulus=2.0 * (1.0 + nu), poisson_ratio=nu)  # c_s = 1
    m = ph.modes_at(rod, w / (2 * math.pi))
    r = rod.speed_ratio_squared
    x = m.wavenumber
    s = m.group_velocity  # c_s = 1: dw/dx
    for xi, si in zip(x, s):
        if xi > 0:
            assert _is_mp_root(xi, w, r, si), (nu, w, xi)
    xs, _ = roots_at_w(r, w)
    for xo in (float(v) for v in xs):
        assert np.any(np.abs(x - xo) <= 1e-8 * xo), (nu, w, xo, x)  # no root missed
    assert len(set(np.round(x, 12))) == x.size  # none returned twice
