"""An independent excitability oracle: L(0,n) transfers from Chebyshev collocation.

Shares no code with pochhammer._shapes / _excitation: the roots and mode shapes come
from the collocation eigen solver's operators (pochhammer.bench.collocation, written
apart from the tracer), its eigenvectors from a linearised quadratic eigenproblem solved
here, the stresses from its differentiation matrices, and the integrals by barycentric
interpolation onto Gauss nodes in s = r^2 (the even integrands are polynomials in s).
"""

import numpy as np
from scipy import linalg

from pochhammer.bench import collocation as col


def _bary(t_nodes, values, t):
    """Barycentric interpolation on Chebyshev points of the second kind."""
    n = t_nodes.size
    w = (-1.0) ** np.arange(n)
    w[0] *= 0.5
    w[-1] *= 0.5
    d = t[:, None] - t_nodes[None, :]
    exact = np.isclose(d, 0.0, atol=1e-15)
    d[exact] = 1.0
    c = w / d
    out = (c @ values) / c.sum(axis=1)
    hit = exact.any(axis=1)
    out[hit] = values[np.argmax(exact[hit], axis=1)]
    return out


def longitudinal_modes(ratio, w, n=48):
    """Every propagating L(0,n) root at w = omega a / c_s: list of (x, I_L, I_P, W(1)),
    with I_L = int_0^1 W r dr, I_P = int_0^1 (U s_rz - W s_zz) r dr (shear modulus 1;
    u_z = i W), on the eigenvector's own scale."""
    lam = 1.0 / ratio - 2.0
    A0, A1, A2, M = col.operators(0, ratio, n, family="longitudinal")
    k = A0.shape[0]
    eye, Z = np.eye(k), np.zeros((k, k))
    L = np.block([[Z, eye], [-(A0 + w * w * M), -A1]])
    R = np.block([[eye, Z], [Z, A2]])
    ev, vecs = linalg.eig(L, R)
    t, D = col.cheb(n)
    h = n // 2
    pos, mir = np.arange(h), n - 1 - np.arange(h)
    r = t[:h]
    fold = lambda Mx, p: Mx[np.ix_(pos, pos)] + p * Mx[np.ix_(pos, mir)]  # noqa: E731
    Du, Dw = fold(D, -1.0), fold(D, 1.0)  # U odd, W even in r -> -r (m = 0)
    s, ws = np.polynomial.legendre.leggauss(60)
    s, ws = 0.5 * (s + 1), 0.5 * ws
    rq = np.sqrt(s)
    full_t = np.concatenate([r, -r[::-1]])
    out = []
    for lam_x, v in zip(ev, vecs.T):
        if not np.isfinite(lam_x) or abs(lam_x.imag) > 1e-8 * max(1.0, abs(lam_x)) or lam_x.real <= 1e-9:
            continue
        x = lam_x.real
        q = v[:k]
        q = q / q[np.argmax(np.abs(q))]
        if np.max(np.abs(q.imag)) > 1e-8:
            continue
        q = q.real
        U, W = q[:h], q[h:]
        U1, W1 = Du @ U, Dw @ W
        delta = U1 + U / r - x * W
        s_rz = x * U + W1
        s_zz = lam * delta - 2 * x * W
        even = U * s_rz - W * s_zz  # even in r
        g = _bary(full_t, np.concatenate([even, even[::-1]]), rq)
        Wq = _bary(full_t, np.concatenate([W, W[::-1]]), rq)
        # int_0^1 f(r) r dr = (1/2) int_0^1 f(sqrt(s)) ds
        out.append((x, 0.5 * np.sum(ws * Wq), 0.5 * np.sum(ws * g), W[0]))
    return sorted(out)
