"""The pipe's F(m,n) at fixed k by the tracer's other view and by the collocation eigen
solver (which misses no root), side by side: what the count tests of test_pipe_flexural
and test_pipe_thin compare, each with its own tolerance for the collocation's error."""

import numpy as np

from pochhammer._kview import frequencies_dimensionless
from pochhammer.bench.collocation import frequencies

#: Wavenumbers k b of the count tests, and the frequency range (omega b / c_s) searched.
X = np.array([0.05, 0.9, 2.7, 6.0])
W_MAX = 16.0
#: Collocation points across the wall.
POINTS = 60


def tracer_and_collocation(r: float, eta: float, m: int):
    """Yield (k b, the tracer's roots w sorted, the collocation's) at each of X; the
    tracer's roots are asserted converged."""
    q, _, w, _, conv, _, _ = frequencies_dimensionless(r, X, W_MAX, order=m, eta=eta)
    assert conv.all()
    for i, xi in enumerate(X):
        ref = frequencies(m, r, xi, W_MAX, POINTS, eta=eta, family="flexural")
        yield xi, np.sort(w[q == i]), ref
