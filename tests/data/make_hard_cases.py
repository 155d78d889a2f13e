"""Regenerate hard_cases.json: the tracer's hard regression cases, with independent values.

Each case's roots come from mpmath.findroot on Eq. (1) as printed (complex Bessel
functions, 40 digits; tests/pochhammer/oracles.py), started from the tracer's roots, and
the root count from the independent bracketing scan. Run from the repository root:
``python tests/data/make_hard_cases.py``. The file records when and how it was made.
"""

import datetime
import json
import sys
from pathlib import Path

import mpmath

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "pochhammer"))
from oracles import r_of, root_mp, scan_k_brackets  # noqa: E402

from pochhammer._tracer import cutoffs_dimensionless, solve_roots  # noqa: E402

CASES = [
    ("extreme nu: 0.499 at w = 50", 0.499, 50.0),
    ("nu = 0 at w = 30 (plane-wave line crossing the branches)", 0.0, 30.0),
    ("large wa: nu = 0.3 at w = 100", 0.3, 100.0),
    ("between the near-degenerate cutoffs 10.1285 and 10.1735 (nu = 0.3)", 0.3, 10.15),
    ("just above both near-degenerate cutoffs (nu = 0.3)", 0.3, 10.18),
]


def main():
    r = r_of(0.3)
    w_c = cutoffs_dimensionless(r, 5.0)[0]
    cases = list(CASES) + [("backward wave: nu = 0.3, between the ZGV point and the cutoff of L(0,2)",
                            0.3, float(w_c * (1 - 1e-3)))]
    out = []
    for name, nu, w in cases:
        r = r_of(nu)
        roots = solve_roots(r, [w])
        lo, _ = scan_k_brackets(r, w, points=400_000)
        xs = []
        with mpmath.workdps(40):
            for x in roots.x:
                xs.append(mpmath.nstr(root_mp(x * (1 + 1e-9), w, r, dps=40), 30) if x > 0 else "0")
        out.append(dict(name=name, poisson_ratio=nu, w=w, scan_root_count=int(lo.size),
                        modes=[int(m) for m in roots.mode], x_mpmath=xs))
    doc = dict(provenance=("x = k a from mpmath.findroot on Eq. (1) (40 digits, tests/pochhammer/"
                           "oracles.py root_mp), started 1e-9 off the tracer's roots; root counts "
                           "from the independent bracketing scan (400 000 points); w = omega a/c_s; "
                           f"generated {datetime.date.today().isoformat()} by tests/data/make_hard_cases.py"),
               cases=out)
    (HERE / "hard_cases.json").write_text(json.dumps(doc, indent=1))


if __name__ == "__main__":
    main()
