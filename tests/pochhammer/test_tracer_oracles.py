"""The tracer against oracles that do not share its method."""

import csv
import math
from pathlib import Path

import mpmath
import numpy as np
import pytest
from oracles import (_real_eq1, count_w_below, group_mp, r_of, rayleigh_love, root_mp,
                     scan_k_brackets)
from scipy.optimize import brentq

import pochhammer as ph
from pochhammer._tracer import cutoffs_dimensionless, solve_roots

DATA = Path(__file__).resolve().parents[1] / "data"


def _check_complete(nu, ws):
    r = r_of(nu)
    roots = solve_roots(r, ws)
    for q, w in enumerate(ws):
        lo, hi = scan_k_brackets(r, w)
        got = np.sort(roots.x[roots.query == q])
        assert got.size == lo.size, f"nu={nu} w={w}: tracer {got.size} roots, scan {lo.size}"
        # one tracer root in every bracket of the scan: none missed, none doubled
        assert np.all((got >= lo) & (got <= hi)), f"nu={nu} w={w}"


@pytest.mark.parametrize("nu", [0.0, 0.1, 0.25, 0.3, 0.45, 0.499])
def test_no_missed_or_doubled_root_up_to_w20(nu):
    _check_complete(nu, np.linspace(0.05, 20.0, 50))


@pytest.mark.slow
@pytest.mark.parametrize("nu", [0.0, 0.05, 0.3, 0.4, 0.499])
def test_no_missed_or_doubled_root_up_to_w100(nu):
    rng = np.random.default_rng(int(nu * 1000))
    _check_complete(nu, np.sort(rng.uniform(20.0, 100.0, 40)))


@pytest.mark.parametrize("nu,w_max", [(0.0, 20.0), (0.3, 20.0), (0.499, 20.0)])
def test_labels_are_ranks_at_fixed_k(nu, w_max):
    """L(0,n) is the n-th frequency at its own k: no branch jumped to a neighbour."""
    r = r_of(nu)
    roots = solve_roots(r, np.linspace(0.5, w_max, 25))
    pick = np.random.default_rng(3).choice(roots.x.size, size=min(60, roots.x.size), replace=False)
    for i in pick:
        if roots.x[i] == 0.0:
            continue
        # just below the root itself: D there is far above round-off, no other root that close
        below = count_w_below(r, roots.x[i], roots.w[i] * (1 - 1e-7))
        assert below == roots.mode[i] - 1, (nu, roots.x[i], roots.w[i], roots.mode[i])


@pytest.mark.slow
def test_labels_are_ranks_at_fixed_k_up_to_w100():
    r = r_of(0.3)
    roots = solve_roots(r, np.linspace(60.0, 100.0, 9))
    pick = np.random.default_rng(4).choice(roots.x.size, size=40, replace=False)
    for i in pick:
        below = count_w_below(r, roots.x[i], roots.w[i] * (1 - 1e-7), points=400_000)
        assert below == roots.mode[i] - 1


def test_near_degenerate_cutoffs_are_separated():
    r = r_of(0.3)
    cut = cutoffs_dimensionless(r, 10.5)
    pair = cut[(cut > 10.0) & (cut < 10.3)]
    assert pair.size == 2
    assert pair == pytest.approx([10.1285, 10.1735], abs=1e-4)  # the values in the issue
    # one is a root of each factor of the k = 0 determinant, to mpmath precision
    with mpmath.workdps(30):
        p = pair[0] * mpmath.sqrt(r)
        alpha_factor = abs(2 * mpmath.besselj(1, p) - p * mpmath.besselj(0, p) / r)
        beta_factor = abs(mpmath.besselj(1, pair[1]))
    assert alpha_factor < 1e-13 and beta_factor < 1e-14
    modes = solve_roots(r, [10.2])
    assert sorted(modes.mode.tolist()) == list(range(1, modes.mode.max() + 1))
    assert {5, 6} <= set(modes.mode.tolist())


def test_cutoffs_solve_the_k0_factorisation_in_mpmath():
    rod = ph.PAPER_ROD
    r = rod.speed_ratio_squared
    w = ph.cutoff_frequencies(rod, 12) * 2 * math.pi * rod.radius / rod.c_s
    with mpmath.workdps(30):
        for wi in w:
            p = wi * mpmath.sqrt(r)
            f1 = abs(mpmath.besselj(1, wi))
            f2 = abs(2 * mpmath.besselj(1, p) - p * mpmath.besselj(0, p) / r)
            assert min(f1, f2) < 1e-13
    # and the tracer finds L(0,n) leaving k = 0 there: just above the cutoff, or just
    # below it on a backward-wave branch (whose frequency falls as k grows)
    for n, wi in enumerate(w[:6], start=2):
        roots = solve_roots(r, [wi * (1 - 1e-7), wi * (1 + 1e-7)])
        ks = roots.x[roots.mode == n]
        assert ks.size >= 1 and ks.min() < 1e-2


def test_l01_below_shear_and_rayleigh_speed_is_traced():
    nu = 0.3
    r = r_of(nu)
    ratio_r = ph.Rod(1.0, 1.0, 1.0, nu).c_rayleigh / ph.Rod(1.0, 1.0, 1.0, nu).c_s
    ws = np.array([5.0, 10.0, 20.0, 40.0])
    roots = solve_roots(r, ws)
    l1 = roots.mode == 1
    x, w = roots.x[l1], roots.w[l1]
    assert np.all(x > w)  # beta^2 < 0 ...
    assert np.all(r * w * w < x * x)  # ... and alpha^2 < 0: both Bessel pairs modified
    assert np.any(w / x < ratio_r)  # the phase speed dips below c_R
    for xi, wi in zip(x, w):
        assert float(root_mp(xi * (1 + 1e-6), wi, r)) == pytest.approx(xi, rel=1e-13)


def test_group_velocity_matches_finite_difference():
    rod = ph.PAPER_ROD
    f = np.array([50e3, 150e3, 300e3, 500e3, 900e3, 1.4e6])
    d = 1e-6
    mid = ph.dispersion(rod, f)
    for br in mid.branches:
        for fi, ki, vg in zip(br.frequency, br.wavenumber, br.group_velocity):
            if abs(vg) < 0.05 * rod.c_s:  # near a cutoff or ZGV point: not a smooth test
                continue
            up = ph.modes_at(rod, fi * (1 + d))
            dn = ph.modes_at(rod, fi * (1 - d))
            # the same branch's nearest root on either side
            ku = up.wavenumber[up.mode == br.mode]
            kd = dn.wavenumber[dn.mode == br.mode]
            ku = ku[np.argmin(abs(ku - ki))]
            kd = kd[np.argmin(abs(kd - ki))]
            fd = 2 * math.pi * fi * 2 * d / (ku - kd)
            assert fd == pytest.approx(vg, rel=1e-6), (br.label, fi)


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_group_velocity_matches_mpmath_to_ten_digits(nu):
    r = r_of(nu)
    roots = solve_roots(r, [0.7, 3.0, 6.5, 12.0, 25.0])
    for i in range(0, roots.x.size, 3):
        if roots.x[i] == 0 or abs(roots.slope[i]) < 0.05:
            continue
        ref = group_mp(roots.x[i], roots.w[i], r)
        assert roots.slope[i] == pytest.approx(float(ref), rel=1e-10)


def _zgv_mp(r, x0, w0):
    """Zero-group-velocity point of Eq. (1): D = 0 and dD/dx = 0 (mpmath, 2-D Newton)."""
    with mpmath.workdps(40):
        f = lambda x, w: _real_eq1(x, w, r)  # noqa: E731
        fx = lambda x, w: mpmath.diff(lambda t: f(t, w), x)  # noqa: E731
        x, w = mpmath.findroot([f, fx], (mpmath.mpf(x0), mpmath.mpf(w0)))
        return float(x), float(w)


def test_group_velocity_vanishes_at_cutoff_and_zgv_point():
    nu = 0.3
    r = r_of(nu)
    w_c2, w_c3 = cutoffs_dimensionless(r, 5.0)[:2]
    for eps in [1e-4, 1e-6]:  # L(0,3) rises from its cutoff; near it c_g ~ sqrt(w - w_c)
        roots = solve_roots(r, [w_c3 * (1 + eps)])
        s = roots.slope[roots.mode == 3]
        assert s.size == 1 and 0 < s[0] < 10 * math.sqrt(eps)
    # L(0,2) for nu = 0.3 is a backward wave: its ZGV point lies just below its cutoff
    w_c = w_c2
    below = solve_roots(r, [w_c * (1 - 1e-3)])
    b2 = below.mode == 2
    assert b2.sum() == 2
    x_z, w_z = _zgv_mp(r, below.x[b2].mean(), w_c * (1 - 1e-3))
    above = solve_roots(r, [w_z * (1 + 1e-8)])
    s = above.slope[above.mode == 2]
    assert s.size == 2 and s[0] < 0 < s[1] and np.max(np.abs(s)) < 1e-2
    assert np.all(np.abs(above.x[above.mode == 2] - x_z) < 1e-2)
    assert 2 not in solve_roots(r, [w_z * (1 - 1e-8)]).mode


@pytest.mark.parametrize("nu", [0.25, 0.3, 0.45])
def test_rayleigh_love_limit_is_second_order_with_fourth_order_remainder(nu):
    rod = ph.Rod(radius=1.0, density=1.0, youngs_modulus=1.0, poisson_ratio=nu)
    errs = []
    for ka in [0.04, 0.02, 0.01]:
        # frequency of L(0,1) at this ka, by root finding on the tracer's k(f)
        target = ka / rod.radius
        f = brentq(lambda ff: ph.modes_at(rod, ff).wavenumber[0] - target,
                   0.5 * ka * rod.c_bar / (2 * math.pi), 1.5 * ka * rod.c_bar / (2 * math.pi),
                   xtol=1e-16, rtol=1e-15)
        c = 2 * math.pi * f / target
        errs.append(c / rod.c_bar - rayleigh_love(nu, ka))
    # the remainder is O((ka)^4): halving ka divides it by 16
    assert errs[0] / errs[1] == pytest.approx(16, rel=0.05)
    assert errs[1] / errs[2] == pytest.approx(16, rel=0.05)


def test_high_frequency_limits():
    nu = 0.3
    rod = ph.Rod(radius=1.0, density=1.0, youngs_modulus=1.0, poisson_ratio=nu)
    r = rod.speed_ratio_squared
    dev_r, dev_s = [], []
    for w in [25.0, 50.0, 100.0]:
        roots = solve_roots(r, [w])
        c = w / roots.x  # phase speed / c_s
        dev_r.append(abs(c[roots.mode == 1][0] * rod.c_s / rod.c_rayleigh - 1))
        dev_s.append([abs(c[roots.mode == n][-1] - 1) for n in (2, 3)])
    assert dev_r[2] < dev_r[1] < dev_r[0] and dev_r[2] < 2e-3  # L(0,1) -> c_R
    dev_s = np.array(dev_s)
    assert np.all(dev_s[2] < dev_s[1]) and np.all(dev_s[1] < dev_s[0])  # L(0,n) -> c_s
    assert np.all(dev_s[2] < 5e-3)


def test_scaling_law_curves_depend_on_fa_and_nu_only():
    rod = ph.PAPER_ROD
    big = rod.scaled(3.7)
    f = np.linspace(10e3, 1.2e6, 40)
    a = ph.dispersion(rod, f)
    b = ph.dispersion(big, f / 3.7)
    assert [x.label for x in a.branches] == [x.label for x in b.branches]
    for x, y in zip(a.branches, b.branches):
        np.testing.assert_allclose(y.wavenumber * big.radius, x.wavenumber * rod.radius,
                                   rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(y.group_velocity, x.group_velocity, rtol=1e-10, atol=1e-9)


#: Bancroft printed 5 significant digits: half a unit of the last digit is 5e-6, and we
#: allow 1e-6 more for the rounding of his own hand computation.
BANCROFT_TOL = 6e-6


@pytest.mark.parametrize("nu,column", [(0.25, "c_over_c0_nu0.25"), (0.3, "c_over_c0_nu0.30")])
def test_bancroft_1941_table(nu, column):
    lines = [ln for ln in (DATA / "bancroft1941_L01.csv").read_text().splitlines()
             if not ln.startswith("#")]
    rows = list(csv.DictReader(lines))
    rod = ph.Rod(radius=1.0, density=1.0, youngs_modulus=1.0, poisson_ratio=nu)
    r = rod.speed_ratio_squared
    c0 = rod.c_bar / rod.c_s
    for row in rows:
        ref = float(row[column])
        if row["d_over_lambda"] == "inf":
            assert rod.c_rayleigh / rod.c_bar == pytest.approx(ref, abs=BANCROFT_TOL)
            continue
        x = math.pi * float(row["d_over_lambda"])  # k a = pi d / Lambda

        def k_minus_target(w):
            roots = solve_roots(r, [w])
            return roots.x[roots.mode == 1][0] - x

        w = brentq(k_minus_target, 0.5 * x, 1.01 * c0 * x, xtol=1e-14)
        assert w / x / c0 == pytest.approx(ref, abs=BANCROFT_TOL), row


def test_mpmath_polish_agrees_with_independent_mpmath_root():
    rod = ph.PAPER_ROD
    r = rod.speed_ratio_squared
    hi = ph.modes_at(rod, 800e3, precision="mpmath", dps=35)
    lo = ph.modes_at(rod, 800e3)
    np.testing.assert_allclose(hi.wavenumber, lo.wavenumber, rtol=1e-12)
    w = 2 * math.pi * 800e3 * rod.radius / rod.c_s
    for k in hi.wavenumber:
        ref = float(root_mp(k * rod.radius * (1 + 1e-7), w, r, dps=35)) / rod.radius
        assert k == pytest.approx(ref, rel=4e-16)


@pytest.mark.parametrize("nu", [1e-15, 3e-14, -1e-13, 1e-11])
def test_tiny_poisson_ratio_is_traced_and_close_to_nu_zero(nu):
    """Near nu = 0 the plane-wave line crosses the branches with gaps ~ nu (see
    NU_ZERO_TOL); the tracer must neither fail nor lose roots there."""
    ws = np.linspace(0.05, 20.0, 30)
    tiny = solve_roots(r_of(nu), ws)
    zero = solve_roots(r_of(0.0), ws)
    assert tiny.x.size == zero.x.size
    np.testing.assert_array_equal(tiny.mode, zero.mode)
    np.testing.assert_allclose(tiny.x, zero.x, rtol=1e-6)  # O(nu) apart, or closer
    _check_complete(nu, ws[::6])


@pytest.mark.parametrize("nu", [-0.5, 0.3])
def test_a_query_exactly_at_a_samples_frequency_gets_the_group_velocity_there(nu):
    """The continuation's samples carry slopes from the iterate before Newton's last step
    (newton_w's early stop): a root asked for exactly at a sample's omega is
    evaluated there again, so its slope is the curve's (mpmath, implicit derivative)."""
    from pochhammer import _tracer as T

    r = r_of(nu)
    br, _ = T._trace(r, 20.0, rtol=T.RTOL)
    inner = np.flatnonzero((br.nodes_x > 0.5) & (br.nodes_s != 0.0) & (br.nodes_w < 20.0))
    picks = inner[np.linspace(0, inner.size - 1, 12).astype(int)]
    roots = solve_roots(r, br.nodes_w[picks])
    for q, j in enumerate(picks):
        at = np.flatnonzero((roots.query == q) & (roots.x == br.nodes_x[j]))
        assert at.size == 1, (nu, j)  # the sample itself is the root
        i = int(at[0])
        ref = float(group_mp(roots.x[i], roots.w[i], r))
        assert abs(roots.slope[i] - ref) <= 1e-11 * max(abs(ref), 1e-3), (nu, j, roots.slope[i], ref)
        assert roots.converged[i] and roots.residual[i] <= 1e-14
