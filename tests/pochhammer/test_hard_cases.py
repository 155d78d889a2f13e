"""The permanent regression set of hard numerical cases (tests/data/hard_cases.json).

Values come from mpmath on Eq. (1) as printed and from the bracketing scan, not from the
tracer; the file says how it was made (tests/data/make_hard_cases.py).
"""

import json
from pathlib import Path

import numpy as np
import pytest
from oracles import r_of

from pochhammer._tracer import solve_roots

DATA = json.loads((Path(__file__).resolve().parents[1] / "data" / "hard_cases.json").read_text())
#: Agreement of the double-precision tracer with the 40-digit mpmath roots (relative).
#: Bounded by conditioning near cutoffs (docs/benchmarks.md), not by the tolerance.
HARD_RTOL = 1e-11


def test_the_file_says_where_its_numbers_come_from():
    assert "mpmath.findroot" in DATA["provenance"] and "generated" in DATA["provenance"]


@pytest.mark.parametrize("case", DATA["cases"], ids=[c["name"] for c in DATA["cases"]])
def test_hard_case(case):
    roots = solve_roots(r_of(case["poisson_ratio"]), [case["w"]])
    assert roots.x.size == case["scan_root_count"] == len(case["x_mpmath"])
    ref = np.array([float(v) for v in case["x_mpmath"]])  # ascending k, as the tracer's
    np.testing.assert_allclose(roots.x, ref, rtol=HARD_RTOL)
    assert roots.mode.tolist() == case["modes"]
