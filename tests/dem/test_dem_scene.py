"""dem scenes: bad input first, then the study's row."""

import math

import numpy as np
import pytest

import dem
from pochhammer import knak2022
from pochhammer import PAPER_ROD


def _row(n=5, d=1.0, r=0.55, m=1.0):
    return dem.Particles(np.arange(n) * d, np.full(n, r), np.full(n, m))


def _scene(**kw):
    base = dict(particles=_row(), interaction=dem.NearestNeighbours(1.5),
                law=dem.NormalSpring(stiffness=10.0), effects=(dem.OverlapRemoval(),),
                sensors=(dem.Sensor(4),))
    base.update(kw)
    return dem.Scene(**base)


@pytest.mark.parametrize("build,name", [
    (lambda: dem.Particles([0, 1], [0.5, 0.5], [1.0, -1.0]), "masses"),
    (lambda: dem.Particles([0, 1], [0.5, 0.0], [1.0, 1.0]), "radii"),
    (lambda: dem.Particles([0, 1, 1], [0.5] * 3, [1.0] * 3), "increasing"),
    (lambda: dem.Particles([0, 1], [0.5] * 3, [1.0] * 2), "one length"),
    (lambda: dem.Particles([0.0], [0.5], [1.0]), "at least 2"),
    (lambda: dem.NormalSpring(), "exactly one"),
    (lambda: dem.NormalSpring(stiffness=1.0, modulus=1.0), "exactly one"),
    (lambda: dem.NormalSpring(stiffness=-1.0), "stiffness"),
    (lambda: _scene(interaction=dem.NearestNeighbours(2.0)), "d <= L_int < 2d"),
    (lambda: _scene(interaction=dem.NearestNeighbours(0.9)), "d <= L_int < 2d"),
    (lambda: _scene(sensors=(dem.Sensor(7),)), "does not exist"),
    (lambda: _scene(excitations=(dem.ForceHistory(-1, [0, 1], [0, 1]),)), "does not exist"),
    (lambda: _scene(effects=(dem.ShearSpring(0.2), dem.Friction(0.5))), "StrengthLimits"),
    (lambda: _scene(effects=(dem.StrengthLimits(1, 1), dem.Friction(0.5))), "ShearSpring"),
    (lambda: _scene(effects=(dem.OverlapRemoval(), dem.OverlapRemoval())), "more than once"),
    (lambda: _scene(sensors=(dem.Sensor(1, direction="lateral"),)), "lateral freedom"),
    (lambda: dem.Sensor(0, "temperature"), "quantity"),
    (lambda: dem.Damping(local=1.0), "local"),
    (lambda: dem.Damping(), "damps nothing"),
    (lambda: dem.ForceHistory(0, [0, 1], [0, 1, 2]), "one length"),
    (lambda: dem.ShearSpring(0.0), "ratio"),
])
def test_bad_scene_is_refused_when_built(build, name):
    with pytest.raises((ValueError, TypeError), match=name):
        build()


def test_dt_at_or_above_the_limit_is_refused():
    scene = _scene()
    limit = dem.critical_timestep(scene)
    with pytest.raises(ValueError, match="stability limit"):
        dem.simulate(scene, duration=1.0, dt=limit)
    with pytest.raises(ValueError, match="dt"):
        dem.simulate(scene, duration=1.0, dt=-1.0)
    with pytest.raises(ValueError, match="record_every"):
        dem.simulate(scene, duration=1.0, record_every=0)


@pytest.mark.parametrize("s,count", sorted(knak2022.PARTICLE_COUNTS.items()))  # Table 1
def test_study_row_counts_and_mass(s, count):
    g = dem.row_geometry(PAPER_ROD, s, length=knak2022.LENGTH)
    assert g.particle_count == count
    rod_mass = PAPER_ROD.density * math.pi * PAPER_ROD.radius ** 2 * 1.0
    assert g.particle_count * g.particle_mass == pytest.approx(rod_mass, rel=1e-14)
    scene = dem.study_row(PAPER_ROD, s, length=knak2022.LENGTH, contact_modulus=knak2022.PUBLISHED_CONTACT_MODULUS[s])
    assert scene.pairs.shape == (count - 1, 2)
    np.testing.assert_allclose(scene.stiffness, knak2022.PUBLISHED_CONTACT_MODULUS[s] * PAPER_ROD.radius)
    assert scene.kernel_name == "axial-linear" and "axial-linear" in scene.describe()
    # overlap removal: the built chain carries no force
    assert np.all(scene.initial_overlap > 0)


def test_describe_names_the_planar_kernel_and_why():
    scene = _scene(effects=(dem.OverlapRemoval(), dem.ShearSpring(0.2)))
    assert scene.kernel_name == "planar-general"
    assert "ShearSpring" in scene.describe()


def test_interaction_rules():
    p = dem.Particles(np.arange(5) * 1.0, np.full(5, 0.55), np.ones(5))
    law = dem.NormalSpring(stiffness=1.0)
    wide = dem.Scene(p, dem.InteractionRange(2.01), law, sensors=(dem.Sensor(0),))
    geo = dem.Scene(p, dem.GeometricContact(), law, sensors=(dem.Sensor(0),))
    assert wide.pairs.shape[0] == 4 + 3  # neighbours and second neighbours
    assert geo.pairs.shape[0] == 4  # 2R = 1.1 < 2d
    em = dem.Scene(p, dem.GeometricContact(), dem.NormalSpring(modulus=2.0), sensors=(dem.Sensor(0),))
    np.testing.assert_allclose(em.stiffness, 2.0 * 2 * 0.55 * 0.55 / 1.1)  # E_c 2RR/(R+R)
