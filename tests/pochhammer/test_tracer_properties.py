"""Property-based checks over random rods and frequencies (hypothesis)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import scan_determinant

import pochhammer as ph
from pochhammer._determinant import scaled_determinant

#: Backward error |D| / (|k D_k| + |omega D_omega|) every returned root must meet: a
#: relative change of (k, omega) of this size would make the determinant vanish. Where
#: the determinant's terms cancel (nu -> -1), double precision cannot evaluate D better
#: than eps times its largest term: the bound is then NOISE_FACTOR times that noise over
#: the same denominator (the roots there are solved in mpmath; it is their evaluation
#: in double here that is noisy).
RESIDUAL_TOL = 1e-13
NOISE_FACTOR = 64 * np.finfo(float).eps


def _noise_floor(x, w, r, Dx, Dw):
    from pochhammer._determinant import bessel_set_numpy

    X = x * x
    A, B = r * w * w - X, w * w - X
    f0a, f1a, _, _ = bessel_set_numpy(A, with_f2=False)
    f0b, f1b, _, _ = bessel_set_numpy(B, with_f2=False)
    terms = (np.abs(2 * A * (B + X) * f1a * f1b) + np.abs((B - X) ** 2 * f0a * f1b)
             + np.abs(4 * X * A * f1a * f0b))
    return NOISE_FACTOR * terms / (np.abs(x * Dx) + np.abs(w * Dw))

rods = st.builds(
    ph.Rod,
    radius=st.floats(1e-4, 0.5),
    density=st.floats(500.0, 20000.0),
    youngs_modulus=st.floats(1e8, 1e12),
    poisson_ratio=st.floats(-0.999, 0.499),
)


def _w_to_f(rod, w):
    return np.asarray(w) * rod.c_s / (2 * np.pi * rod.radius)


@settings(max_examples=40, deadline=None)
@given(rod=rods, w=st.lists(st.floats(0.01, 30.0), min_size=1, max_size=6))
def test_every_root_satisfies_the_determinant(rod, w):
    curves = ph.dispersion(rod, _w_to_f(rod, w))
    a, cs = rod.radius, rod.c_s
    for br in curves.branches:
        x = br.wavenumber * a
        ww = 2 * np.pi * br.frequency * a / cs
        D, Dx, Dw, _ = scaled_determinant(x, ww, rod.speed_ratio_squared)
        back = np.abs(D) / (np.abs(x * Dx) + np.abs(ww * Dw))
        bound = np.maximum(RESIDUAL_TOL, _noise_floor(x, ww, rod.speed_ratio_squared, Dx, Dw))
        assert np.all(back <= bound)
        assert np.all(br.residual <= bound)
        # and with the oracle's independent evaluation: a sign change right across the root
        # (1e-9 either side, or further where the noise floor says D cannot be resolved)
        delta = np.maximum(1e-9, 100 * _noise_floor(x, ww, rod.speed_ratio_squared, Dx, Dw))
        up = scan_determinant(x * (1 + delta) + 1e-12, ww, rod.speed_ratio_squared)
        dn = scan_determinant(x * (1 - delta) - 1e-12, ww, rod.speed_ratio_squared)
        ok = (np.sign(up) != np.sign(dn)) | (x == 0)
        assert np.all(ok | (np.abs(br.group_velocity) < 1e-3 * cs))  # not at a double root


@settings(max_examples=40, deadline=None)
@given(rod=rods, w=st.lists(st.floats(0.01, 30.0), min_size=1, max_size=6))
def test_velocities_finite_and_labels_consistent(rod, w):
    f = _w_to_f(rod, w)
    for fi in f:
        m = ph.modes_at(rod, float(fi))
        assert np.all(np.diff(m.wavenumber) >= 0)
        assert np.all(np.isfinite(m.group_velocity))
        assert np.all(np.isfinite(m.phase_velocity[m.wavenumber > 0]))
        # branches are ordered at fixed k, so the modes present are L(0,1) .. L(0,N)
        present = sorted(set(m.mode.tolist()))
        assert present == list(range(1, len(present) + 1))
        # one root per branch, or two on a backward-wave stretch (one with c_g < 0)
        for n in present:
            vg = m.group_velocity[m.mode == n]
            assert vg.size in (1, 2)
            if vg.size == 2:
                assert vg.min() <= 0 <= vg.max()
        # the group velocity never exceeds the dilatational speed (energy bound)
        assert np.all(np.abs(m.group_velocity) <= rod.c_p * (1 + 1e-9))
