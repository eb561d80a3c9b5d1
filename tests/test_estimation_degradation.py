"""Seeded sensor degradation: determinism, the outlier share, outage windows, the clean start, VO scale drift."""

import numpy as np
import pytest

from irobotics.errors import ConfigError
from irobotics.estimation.degradation import GpsModel, VoModel, compass, degrade_gps, visual_odometry


def _truth():
    t = np.arange(0.0, 600.0, 1.0)
    return t, np.c_[8 * t, np.zeros_like(t), np.zeros_like(t)]


def test_seeded_and_independent():
    t, x = _truth()
    a, b, c = (degrade_gps(t, x, s) for s in ([5], [5], [6]))
    np.testing.assert_array_equal(a.xyz, b.xyz)
    assert not np.allclose(np.nan_to_num(a.xyz), np.nan_to_num(c.xyz))
    both = degrade_gps(t, x, [5, 6])
    np.testing.assert_array_equal(both.xyz[1], c.xyz[0])  # a batch draws each seed as alone


def test_outliers_outages_and_clean_start():
    t, x = _truth()
    m = GpsModel(outlier_rate=0.05, outages=2, outage_s=60.0, clean_start_s=10.0, outage_after_s=60.0)
    g = degrade_gps(t, x, list(range(40)), m)
    assert 0.03 < g.outlier.mean() < 0.07
    assert not g.outlier[:, t < 10].any() and not g.outage[:, t < 60].any()
    assert np.all(g.outage.sum(1) == 120)  # two windows of 60 one-second epochs, not overlapping
    assert np.all(np.isnan(g.xyz[g.outage]))
    jump = np.linalg.norm((g.xyz - x)[..., :2], axis=-1)
    assert jump[g.outlier].min() > 20 - 4 * 3 - 3  # 20-60 m moves (minus noise and bias)
    ok = ~g.outage & ~g.outlier
    white = (g.xyz - x - g.bias)[ok][:, :2]
    assert abs(white.std() - 3.0) < 0.15


def test_vo_and_compass():
    vo = visual_odometry(lambda t: np.c_[5 * t, 0 * t, 0 * t], 0.0, 100.0, [1, 2], VoModel(sigma=0.0, scale_rw=0.002))
    assert vo.speed.shape == (2, 1000)
    np.testing.assert_allclose(vo.speed, 5 * vo.scale)
    assert 0 < np.abs(vo.scale - 1).max() < 0.1
    h = compass(np.zeros(1000), [3], sigma=0.01, offset_sigma=0.0)
    assert abs(h.std() - 0.01) < 0.002


def test_bad_models_are_refused():
    with pytest.raises(ConfigError, match="gps.outlier_rate"):
        GpsModel(outlier_rate=1.5)
    with pytest.raises(ConfigError, match="vo.rate_hz"):
        VoModel(rate_hz=0)
