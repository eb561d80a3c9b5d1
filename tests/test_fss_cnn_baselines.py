"""The baselines of the FSS-CNN learning curves (irobotics/agents/fss_cnn/baselines.py)."""

import numpy as np
import pytest

from irobotics.agents.fss_cnn.baselines import NearestNeighbour, ScatteringLogReg
from irobotics.datasets.laser_patterns import generate


@pytest.fixture(scope="module")
def terrain():
    x, y = generate(30, 5)
    hx, hy = generate(300, 31337)
    return x, y, hx, hy


def test_scattering_coefficients_are_nearly_shift_invariant():
    """Scattering is stable to small translations (Mallat 2012): a 1-px shift moves the coefficients far less than
    another pattern does."""
    x, _ = generate(3, 9)
    sc = ScatteringLogReg()
    f = sc.transform(x)
    shifted = sc.transform(np.roll(x[:1], 1, axis=2))
    own = np.linalg.norm(shifted[0] - f[0]) / np.linalg.norm(f[0])
    other = min(np.linalg.norm(f[k] - f[0]) / np.linalg.norm(f[0]) for k in (1, 2))
    assert f.shape == (3, 81 * 4 * 4)
    assert own < 0.5 * other, (own, other)


def test_scattering_logreg_learns_terrain_from_30_patterns_and_shuffled_labels_do_not(terrain):
    x, y, hx, hy = terrain
    acc = float((ScatteringLogReg().fit(x, y).predict(hx) == hy).mean())
    wrong = np.random.default_rng(0).permutation(y)
    shuffled = float((ScatteringLogReg().fit(x, wrong).predict(hx) == hy).mean())
    # measured: 0.96 after 30 patterns (dev seeds 100-102: 0.956-0.976), shuffled labels near chance (0.25)
    assert acc >= 0.85 and shuffled <= 0.5, (acc, shuffled)


def test_one_class_seen_predicts_it_and_unfitted_model_refuses():
    x, _ = generate(4, 1)
    assert (ScatteringLogReg().fit(x[:2], np.array([3, 3])).predict(x) == 3).all()
    with pytest.raises(ValueError, match="fit"):
        ScatteringLogReg().predict(x)


def test_nearest_neighbour_returns_the_label_of_the_closest_pattern():
    a = np.zeros((2, 19, 19), bool)
    a[0, 5, :] = True
    a[1, :, 5] = True
    q = a[1].copy()
    q[0, 0] = True
    assert NearestNeighbour(a, np.array([0, 1])).predict(q[None]).tolist() == [1]
