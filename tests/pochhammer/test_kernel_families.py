"""Each family of determinants has its own compiled kernels: tracing a solid rod neither
compiles nor loads a pipe's determinant (which had tripled the rod's first-call compile
time when one kernel served every form)."""

import os
import subprocess
import sys

import numpy as np
import pytest

from pochhammer import _kernels as K


def test_every_form_maps_to_the_family_of_its_determinant():
    rod, pipe_l, pipe_f = K.family(K.FORM_GENERAL), K.family(K.FORM_PIPE_L), K.family(K.FORM_PIPE_F + 1)
    assert rod.det3 is K.det_rod and pipe_l.det3 is K.det_pipe_l and pipe_f.det3 is K.det_pipe_f
    for form in (K.FORM_NU0, K.FORM_FLEXURAL + 1, K.FORM_FLEXURAL + 10):
        assert K.family(form) is rod
    assert K.family(K.FORM_PIPE_L_NU0) is pipe_l
    assert K.family(K.FORM_PIPE_F + 10) is pipe_f
    assert len({id(f.trace) for f in (rod, pipe_l, pipe_f)}) == 3


_PROBE = """
import numpy as np, pochhammer as ph
from pochhammer import _kernels as K, _pipe_flexural as PF, _pipe_longitudinal as PL
ph.dispersion(ph.Rod(0.01, 7850.0, 2.1e11, 0.3), np.linspace(1e3, 2e5, 20))
ph.dispersion(ph.Rod(0.01, 7850.0, 2.1e11, 0.3), np.linspace(1e3, 2e5, 20), family="flexural", order=2)
print(len(K.det_rod.signatures), len(PF.pipe_f_det.signatures), len(PL.pipe_det.signatures),
      len(K.family(K.FORM_PIPE_F).trace.signatures))
"""


@pytest.mark.slow
def test_a_solid_rod_compiles_no_pipe_determinant(tmp_path):
    # an empty Numba cache: every kernel the rod needs is compiled, and with it every
    # function it links
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True, env=env,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    rod, pipe_f, pipe_l, pipe_trace = (int(v) for v in out.stdout.split())
    assert rod >= 1
    assert (pipe_f, pipe_l, pipe_trace) == (0, 0, 0)


def test_the_rod_family_gives_the_rods_determinant():
    from pochhammer._bessel_table import bessel_table

    tab = bessel_table(20.0, 0)
    x, w, r = 1.3, 2.7, 0.3
    direct = K.det_rod(x, w, r, K.FORM_GENERAL, tab)
    w_root, ok, _, _ = K.family(K.FORM_GENERAL).newton_w(x, w, r, K.FORM_GENERAL, tab, 1e-14, 50)
    assert ok
    assert abs(K.det_rod(x, w_root, r, K.FORM_GENERAL, tab)[0]) <= 1e-10 * abs(direct[0])
    assert np.isfinite(direct).all()
