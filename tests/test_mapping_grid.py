"""The log-odds grid of Alban et al.'s Table I / eqs. (8)-(11), checked by hand, and its inverse sensor model."""

import numpy as np
import pytest

from irobotics.errors import ConfigError
from irobotics.mapping.config import GridConfig
from irobotics.mapping.grid import MapCreator, OccupancyGrid, logit


def test_table_one_by_hand():
    # 1 x 6 row of 1 m cells, sensor in cell 0, one beam ending in cell 3 on an obstacle
    cfg = GridConfig(resolution=1.0, p_prior=0.3, p_occ=0.8, p_free=0.2, l_min=-10, l_max=10)
    g = OccupancyGrid((1, 6), (0.0, 0.0), cfg)
    l0, lo, lf = np.log(0.3 / 0.7), np.log(0.8 / 0.2), np.log(0.2 / 0.8)
    assert g.log_odds[0, 0] == pytest.approx(l0)
    g.update([0.5, 0.5], [[3.5, 0.5]], [True])
    # line 3: l_t = l_{t-1} + ism - l0 -> a cell at its prior takes the value of the inverse sensor model
    np.testing.assert_allclose(g.log_odds[0], [lf, lf, lf, lo, l0, l0], rtol=1e-6)
    g.update([0.5, 0.5], [[3.5, 0.5]], [True])
    np.testing.assert_allclose(g.log_odds[0, :4], [2 * lf - l0] * 3 + [2 * lo - l0], rtol=1e-6)
    # line 5: cells outside the perceptual range keep their value
    assert g.log_odds[0, 4] == pytest.approx(l0) and g.log_odds[0, 5] == pytest.approx(l0)
    # eq. (9)
    p = g.probability()[0, 3]
    assert p == pytest.approx(1 - 1 / (1 + np.exp(2 * lo - l0)))
    assert logit(0.8) == pytest.approx(lo)


def test_clamping_and_ros_values():
    cfg = GridConfig(resolution=1.0, l_min=-2.0, l_max=1.5)
    g = OccupancyGrid((1, 4), (0.0, 0.0), cfg)
    for _ in range(20):
        g.update([0.5, 0.5], [[2.5, 0.5]], [True])
    assert g.log_odds[0, 0] == pytest.approx(-2.0) and g.log_odds[0, 2] == pytest.approx(1.5)
    np.testing.assert_array_equal(g.occupancy()[0], [0, 0, 100, -1])


def test_inverse_sensor_model_on_a_synthetic_scan():
    # a round room of radius 2 m seen from its centre by 720 beams: inside free, ring occupied, outside unknown
    cfg = GridConfig(resolution=0.05)
    g = OccupancyGrid((120, 120), (-3.0, -3.0), cfg)
    a = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    ends = 2.0 * np.stack([np.cos(a), np.sin(a)], 1)
    for _ in range(4):
        g.update([0.0, 0.0], ends, np.ones(720, bool))
    occ = g.occupancy()
    yy, xx = np.mgrid[0:120, 0:120]
    r = np.hypot(-3 + (xx + 0.5) * 0.05, -3 + (yy + 0.5) * 0.05)
    assert (occ[r < 1.9] == 0).all()
    assert (occ[r > 2.1] == -1).all()
    ring = (occ == 100)
    assert ring.sum() > 200 and np.all(np.abs(r[ring] - 2.0) < 0.08)


def test_free_beams_clear_their_end_cell_and_the_map_creator_gates_scans():
    g = OccupancyGrid((1, 10), (0.0, 0.0), GridConfig(resolution=1.0, linear_update=0.5, angular_update=0.2))
    g.update([0.5, 0.5], [[4.5, 0.5]], [False])
    assert (g.log_odds[0, :5] < 0).all() and (g.log_odds[0, 5:] == 0).all()
    mc = MapCreator(g)
    assert mc.add(0.0, np.array([0.5, 0.5, 0.0]), [0.5, 0.5], [[2.5, 0.5]], [True])
    assert not mc.add(0.1, np.array([0.6, 0.5, 0.1]), [0.6, 0.5], [[2.5, 0.5]], [True])  # moved 0.1 m, turned 0.1 rad
    assert mc.add(0.2, np.array([0.6, 0.5, 0.3]), [0.6, 0.5], [[2.5, 0.5]], [True])  # turned 0.3 rad
    assert mc.integrated == 2


def test_bad_grid_input():
    with pytest.raises(ConfigError, match="env.grid.p_occ"):
        GridConfig(p_occ=0.4)
    g = OccupancyGrid((4, 4), (0, 0), GridConfig(resolution=1.0))
    with pytest.raises(ValueError, match="finite"):
        g.update([np.nan, 0.0], [[1.0, 1.0]], [True])
