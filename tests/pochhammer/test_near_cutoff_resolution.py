"""Roots just above a cutoff, where k -> 0: the solid rod's roots meet rtol there too.

Near a cutoff w_c the branch is w = w_c + c x^2, so the condition number of x at fixed w,
|w / (x dw/dx)|, grows as 1/x^2: at w / w_c - 1 = 1e-8 a double root carries errors of
1e-9 to 1e-7, however exactly the determinant is written. Such a root must be resolved
again (in mpmath) or flagged, never returned as converged with that error. The oracles
are written apart from the tracer: Eq. (1) in complex mpmath (L(0,n), oracles.root_mp)
and the flexural determinant built from the potentials (flex_oracle.det_mp).
"""

import math

import numpy as np
import pytest
from flex_oracle import root_near as _flex_root_mp
from oracles import r_of, root_mp

from pochhammer._tracer import cutoffs_dimensionless, solve_roots

RTOL = 1e-12
OFFSETS = (1e-8, 1e-6, 1e-4)


def _lowest(roots):
    i = int(np.argmin(roots.x))
    return roots.x[i], bool(roots.converged[i])


@pytest.mark.parametrize("nu", [0.3, -0.5, 0.45])
def test_l0n_roots_just_above_a_cutoff_meet_rtol(nu):
    r = r_of(nu)
    tested = 0
    for wc in cutoffs_dimensionless(r, 17.0):
        for d in OFFSETS:
            w = wc * (1 + d)
            x, conv = _lowest(solve_roots(r, np.array([w]), rtol=RTOL))
            if x > 0.1:  # this cutoff's branch leaves k = 0 backwards (L(0,2)'s ZGV): not small
                continue
            ref = float(root_mp(x, w, r, dps=60))
            assert conv
            err = abs(x - ref) / ref
            assert err <= RTOL, (nu, wc, d, x, err)
            tested += 1
    assert tested >= 6


@pytest.mark.parametrize("m, nu", [(1, 0.3), (2, -0.5), (3, 0.45)])
def test_fmn_roots_just_above_a_cutoff_meet_rtol(m, nu):
    import pochhammer as ph

    r = r_of(nu)
    rod = ph.Rod.from_speeds(radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)
    cuts = ph.cutoff_frequencies(rod, 4, family="flexural", order=m) * 2 * math.pi
    tested = 0
    for wc in cuts:
        for d in OFFSETS:
            w = wc * (1 + d)
            x, conv = _lowest(solve_roots(r, np.array([w]), rtol=RTOL, order=m))
            if x > 0.1:
                continue
            ref = float(_flex_root_mp(m, x, w, r))
            assert conv
            err = abs(x - ref) / ref
            assert err <= RTOL, (m, nu, wc, d, x, err)
            tested += 1
    assert tested >= 4


@pytest.mark.parametrize("m, nu, eta", [(0, -0.5, 0.3), (0, 0.45, 0.8), (3, 0.0, 0.4), (3, 0.3, 0.5)])
def test_pipe_roots_just_above_a_cutoff_meet_rtol(m, nu, eta):
    """The same for a pipe, against the Gazis determinants of pipe_oracle (L(0,n)) and
    pipe_flex_oracle (F(m,n)), mpmath's own Bessel functions: the cases where the double
    roots were 1e-8 (L(0,n)) and 2e-7 (F(3,n)) off at w / w_c - 1 = 1e-8, unflagged."""
    import pipe_flex_oracle as PF
    import pipe_oracle as PL

    import pochhammer as ph

    r = r_of(nu)
    pipe = ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)
    family = "flexural" if m else "longitudinal"
    tested = 0
    for wc in ph.cutoff_frequencies(pipe, 3, family=family, order=m) * 2 * math.pi:
        for d in OFFSETS:
            w = wc * (1 + d)
            x, conv = _lowest(solve_roots(r, np.array([w]), rtol=RTOL, order=m, eta=eta))
            if x > 0.1:
                continue
            ref = PF.mp_root_near(m, x, w, r, eta, dps=50) if m else PL.mp_root_near(x, w, r, eta, dps=50)
            assert conv
            err = abs(x - ref) / ref
            assert err <= RTOL, (m, nu, eta, wc, d, x, err)
            tested += 1
    assert tested >= 3


#: (family order m, nu, eta) of the bound's calibration check: a solid rod (eta 0) and
#: pipes, the cases whose ratios of error to bound were the largest in the calibration
#: (docs/method.md, "A resolution bound on every root").
CALIBRATION = [(0, -0.5, 0.0), (1, -0.5, 0.0), (2, 0.1, 0.0), (0, 0.45, 0.8), (3, 0.3, 0.5), (3, 0.0, 0.4)]


@pytest.mark.slow
@pytest.mark.parametrize("m, nu, eta", CALIBRATION)
def test_the_resolution_bound_is_three_times_the_double_roots_error(m, nu, eta, monkeypatch):
    """The bound (root_noise) of the double roots themselves, taken before any rescue,
    is at least 3x their actual error against the oracles, from f / f_c - 1 = 1e-8 to
    1e-2 above each cutoff (where the errors grow as 1 / k^2)."""
    import pipe_flex_oracle as PF
    import pipe_oracle as PL

    import pochhammer as ph
    from pochhammer import _tracer as T

    r = r_of(nu)
    if eta:
        geo = ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)
    else:
        geo = ph.Rod.from_speeds(radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)
    family = "flexural" if m else "longitudinal"
    real_noise = T.root_noise
    worst = math.inf
    for wc in ph.cutoff_frequencies(geo, 3, family=family, order=m) * 2 * math.pi:
        for d in (1e-8, 1e-6, 1e-4, 1e-3, 1e-2):
            w = wc * (1 + d)
            with monkeypatch.context() as mp:  # the double roots, as the kernel left them
                mp.setattr(T, "root_noise", lambda x, *a: np.zeros(len(x)))
                roots = solve_roots(r, np.array([w]), order=m, eta=eta, strict=False)
            i = int(np.argmin(roots.x))
            x = roots.x[i]
            if x > 1.0:
                continue
            if eta:
                ref = PF.mp_root_near(m, x, w, r, eta, dps=50) if m else PL.mp_root_near(x, w, r, eta, dps=50)
            else:
                ref = float(_flex_root_mp(m, x, w, r)) if m else float(root_mp(x, w, r, dps=60))
            err = abs(x - ref) / ref
            if err > 1e-14:
                form = T._form(r, m, eta)
                tab = T._table(r, eta, m, w + 3.0)
                bound = real_noise(np.array([x]), np.array([w]), r, form, tab)[0]
                worst = min(worst, bound / err)
    assert worst >= 3.0, worst


@pytest.mark.parametrize("m, eta", [(0, 0.0), (1, 0.0), (0, 0.3)])
def test_precision_mpmath_polishes_the_noisy_roots_to_double_rounding(m, eta):
    """With precision="mpmath" a root the double determinant cannot resolve is polished
    to that precision too (it had been polished to a thousandth of rtol only, 2.4e-15
    off in the benchmark's W3), so the returned float is the oracle's rounded."""
    import pipe_oracle as PL

    r = r_of(-0.5 if eta else 0.3)
    if eta:
        import pochhammer as ph

        pipe = ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)
        wc = float(ph.cutoff_frequencies(pipe, 2, family="longitudinal")[1]) * 2 * math.pi
    elif m:
        wc = 2.8170609158316613  # F(1,n)'s plane-strain cutoff at nu 0.3
    else:
        wc = float(cutoffs_dimensionless(r, 5.0)[1])  # the dilatational cutoff near 3.98
    for d in (1e-6, 1e-3):
        w = wc * (1 + d)
        x, conv = _lowest(solve_roots(r, np.array([w]), order=m, eta=eta, precision="mpmath", dps=30))
        assert conv and x < 0.3
        if eta:
            ref = PL.mp_root_near(x, w, r, eta, dps=60)
        else:
            ref = float(_flex_root_mp(m, x, w, r, dps=60)) if m else float(root_mp(x, w, r, dps=60))
        assert abs(x - ref) <= 2.3e-16 * ref, (m, eta, d, x, ref)


def test_precision_mpmath_polishes_f11_near_the_origin_to_double_rounding():
    """The same for F(1,1) near the origin, where a root above the k a the double
    determinant is trusted from, but with a bound above rtol, was taken in double
    precision from the 3x3 over w^2 (the benchmark's W3 at dps 20 and 30: 2.4e-15 off
    its 40-digit reference at w = 0.07, k a = 0.30), and one below it was polished to a
    thousandth of rtol only."""
    r = r_of(0.3)
    for w in (0.01, 0.05, 0.0700300300300300, 0.2):
        roots = solve_roots(r, np.array([w]), order=1, precision="mpmath", dps=30)
        x = roots.x[roots.mode == 1][0]
        ref = float(_flex_root_mp(1, x, w, r, dps=60))
        assert abs(x - ref) <= 2.3e-16 * ref, (w, x, ref)
