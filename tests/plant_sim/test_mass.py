"""The mass matrix's inverse in Python floats (plant_sim.mass.inverse6): right, and the same bits
whatever BLAS the machine has (it uses none)."""

import random

import numpy as np
import pytest

from plant_sim.mass import inverse6
from plant_sim.plant import Plant, load_plant_config


def test_inverse6_inverts_the_plants_mass_matrix_and_random_ones():
    p = Plant(load_plant_config())
    mt = p.mass.m_rb + p.mass.m_a
    inv = np.array(inverse6(mt.tolist()))
    assert np.allclose(inv @ mt, np.eye(6), atol=1e-12)
    rnd = random.Random(3)
    for _ in range(50):
        a = [[rnd.uniform(-5, 5) + (40.0 if i == j else 0.0) for j in range(6)] for i in range(6)]
        assert np.allclose(np.array(inverse6(a)) @ np.array(a), np.eye(6), atol=1e-12)
    # pivoting: a zero on the diagonal is no obstacle
    perm = [[1.0 if j == (i + 1) % 6 else 0.0 for j in range(6)] for i in range(6)]
    assert np.array_equal(np.array(inverse6(perm)), np.array(perm).T)


def test_inverse6_refuses_a_singular_matrix():
    a = [[1.0] * 6 for _ in range(6)]
    with pytest.raises(ValueError, match="singular"):
        inverse6(a)


def test_the_plants_inverse_mass_is_inverse6s():
    p = Plant(load_plant_config())
    mt = (p.mass.m_rb + p.mass.m_a).tolist()
    assert p.mass.minv == tuple(tuple(r) for r in inverse6(mt))
