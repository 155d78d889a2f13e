"""Test helpers that count what the code under test does (no oracles here)."""

import pochhammer._tracer as tracer


def count_mp_evaluations(monkeypatch, module, name):
    """Wrap ``module.name`` so that each call records (its positional arguments, the
    mpmath determinant evaluations it made); returns the list the records go to."""
    calls, evaluations = [], []
    real, real_det = getattr(module, name), tracer.mp_determinant

    def wrapped(*a, **k):
        before = len(evaluations)
        out = real(*a, **k)
        calls.append((a, len(evaluations) - before))
        return out

    monkeypatch.setattr(module, name, wrapped)
    monkeypatch.setattr(tracer, "mp_determinant", lambda *a, **k: evaluations.append(a) or real_det(*a, **k))
    return calls
