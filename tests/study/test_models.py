"""The study's rows: stiffness sources and the properties table (the paper's Table 1)."""

import pytest

from pochhammer import PAPER_ROD, knak2022
from pochhammer import study as st


def test_properties_table_for_both_stiffness_sources():
    rows = st.properties_table(PAPER_ROD, (0.95, 1.15), length=knak2022.LENGTH, geometric_contacts=False)
    assert [(r.spacing_over_radius, r.stiffness_source) for r in rows] == [
        (0.95, "calibrated"), (0.95, "published"), (1.15, "calibrated"), (1.15, "published")]
    for r in rows:
        assert r.interaction == "nearest"
        # nearest neighbours: the exact tensile test, the end-force reading and the
        # long-wave formula are one number
        assert r.youngs_modulus_dem == pytest.approx(r.youngs_modulus_long_wave, rel=1e-12)
        assert r.youngs_modulus_end_force == pytest.approx(r.youngs_modulus_long_wave, rel=1e-12)
        assert r.contact_stiffness == pytest.approx(r.contact_modulus * PAPER_ROD.radius)
        assert r.particle_count == knak2022.PARTICLE_COUNTS[r.spacing_over_radius]
        if r.stiffness_source == "calibrated":
            assert r.youngs_modulus_dem == pytest.approx(PAPER_ROD.youngs_modulus, rel=1e-3)


def test_published_stiffness_needs_a_listed_spacing():
    with pytest.raises(ValueError, match="spacing_over_radius=1.1 has no published contact"):
        st.model_stiffness(PAPER_ROD, 1.1, "published", length=1.0)
    with pytest.raises(ValueError, match="source='guessed'"):
        st.model_stiffness(PAPER_ROD, 1.03, "guessed", length=1.0)
    kn, e = st.model_stiffness(PAPER_ROD, 1.03, "published", length=1.0, modulus=False)
    assert kn == knak2022.PUBLISHED_CONTACT_MODULUS[1.03] * PAPER_ROD.radius and e is None


def test_the_095R_row_with_geometric_contacts_reads_two_moduli():
    rows = st.properties_table(PAPER_ROD, (0.95, 1.03), length=knak2022.LENGTH)
    assert [(r.spacing_over_radius, r.stiffness_source, r.interaction) for r in rows] == [
        (0.95, "calibrated", "nearest"), (0.95, "published", "nearest"),
        (0.95, "calibrated", "geometric"), (0.95, "published", "geometric"),
        (1.03, "calibrated", "nearest"), (1.03, "published", "nearest")]
    pub = rows[3]
    lw = pub.youngs_modulus_long_wave  # K_n d / (pi R^2): one spring across each section
    assert pub.youngs_modulus_end_force == pytest.approx(3 * lw, rel=1e-12)
    assert 4.9 * lw < pub.youngs_modulus_dem < 5 * lw
    # Table 1's 207.30 GPa is the end-force reading, not the tensile modulus
    assert pub.youngs_modulus_end_force == pytest.approx(knak2022.TABLE1_YOUNGS_MODULUS_DEM[0.95], rel=7e-3)
    cal = rows[2]
    assert cal.youngs_modulus_dem == pytest.approx(PAPER_ROD.youngs_modulus, rel=1e-12)


def test_tasks_refer_to_the_wavenumber_table_instead_of_carrying_it():
    """A study's tasks carry None for the table this process made for their
    configuration (120 kB each, 125 tasks), and a worker that has no table makes the same
    one; any other table is carried as it is."""
    import pickle

    import numpy as np

    import signals as sg
    from pochhammer.study import models

    cfg = st.StudyConfig(frequencies=(100e3,))
    table = models._wavenumber_table(cfg)
    assert models._wavenumber_table(cfg) is table
    assert models._task_wavenumber(cfg, table) is None
    other = sg.l01_wavenumber_table(cfg.rod, cfg.theory_times)
    assert models._task_wavenumber(cfg, other) is other
    assert len(pickle.dumps(st.pipeline._tasks(cfg, (1.0,), table))) < len(pickle.dumps(table)) / 10
    models._WAVENUMBER_TABLES.clear()  # as in a worker started without this process's
    remade = models._worker_wavenumber(cfg, None)
    assert remade is not table
    np.testing.assert_array_equal(remade.omega, table.omega)
    np.testing.assert_array_equal(remade.k, table.k)
    assert models._worker_wavenumber(cfg, other) is other
