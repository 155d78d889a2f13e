"""Auxetic solids, -1 < nu < 0: valid input the tracer must answer. As nu -> -1 the
terms of the determinant cancel to 1e-7 near L(0,1) (its phase speed falls to
c_0 = c_s sqrt(2(1 + nu))), so double-precision Newton stalls at the rounding noise; such
roots are solved again in mpmath. The reference is the mpmath oracle of mp_oracle.py."""

import subprocess
import sys

import numpy as np
import pytest
from mp_oracle import roots_at_w
from oracles import r_of

import pochhammer as ph
from pochhammer._tracer import solve_roots

EPS = np.finfo(float).eps


def test_the_fuzz_case_is_answered():
    """nu = -0.83 raised 'root of L(0,1) did not converge'; there is one clean root."""
    rod = ph.Rod(radius=1.0, density=1.0, youngs_modulus=0.34, poisson_ratio=-0.83)
    m = ph.modes_at(rod, 0.15915494309189535)
    assert m.label == ("L(0,1)",) and m.converged.all()
    assert m.wavenumber[0] == pytest.approx(2.180522634, rel=1e-9)


@pytest.mark.parametrize("nu", [-0.5, -0.8, -0.9, -0.95, -0.99, -0.999])
def test_every_root_against_mpmath(nu):
    r = r_of(nu)
    for w in (0.05, 0.5, 1.0, 3.0, 8.0, 20.0):
        xs, ss = roots_at_w(r, w)
        xo = np.array([float(v) for v in xs])
        so = np.array([float(v) for v in ss])
        got = solve_roots(r, np.array([w]))  # strict: every root converged, or an error
        assert got.x.size == xo.size, (nu, w, got.x, xo)
        kappa = np.abs(w / (xo * so))
        np.testing.assert_allclose(got.x, xo, rtol=1e-10 + 64 * EPS * kappa.max())
        np.testing.assert_allclose(got.slope, so, rtol=0, atol=1e-9 + 64 * EPS * kappa.max())
        # one label per branch, two only for the two roots of a backward wave
        for n in np.unique(got.mode):
            slopes = got.slope[got.mode == n]
            assert slopes.size == 1 or (slopes.size == 2 and slopes.min() < 0 < slopes.max())


def test_curves_cli_lists_every_branch_it_names():
    p = subprocess.run([sys.executable, "-m", "pochhammer", "curves", "--poisson-ratio", "-0.9",
                        "--fmax", "600e3", "--points", "61"], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    rows = [ln.split() for ln in p.stdout.splitlines() if ln.startswith("L(0,")]
    assert len(rows) >= 2 and all(int(r[2]) > 0 for r in rows)
