"""Laser patterns and irobotics/TerrainPatrol-v0: checkers, determinism, rewards, default policy."""

import gymnasium as gym
import numpy as np
import pytest

import irobotics.envs  # noqa: F401
from irobotics.datasets.laser_patterns import CLASSES, Scene, generate, paper_set, render
from irobotics.envs.terrain.env import RESPONSE, ClassProbabilities, ResponsePolicy, TerrainPatrolEnv


def test_paper_set_has_the_twelve_patterns_of_simulation_1():
    x, y = paper_set()
    assert x.shape == (12, 19, 19) and x.dtype == bool
    assert [CLASSES[k] for k in y] == ["corner"] * 5 + ["stairs"] * 4 + ["clear"] + ["obstacle"] * 2
    assert (x.sum((1, 2)) >= 8).all()  # every pattern shows a line
    assert len({p.tobytes() for p in x}) == 12


def test_geometry_flat_floor_gives_a_straight_line_and_terrain_bends_it():
    clear = render(Scene(2, thickness=1))
    rows, cols = np.nonzero(clear)
    fit = np.polyfit(cols, rows, 1)
    assert np.abs(np.polyval(fit, cols) - rows).max() <= 1.0  # one straight line (to pixel rounding)
    assert abs(np.degrees(np.arctan(fit[0]))) > 10  # a diagonal across the image, not a row
    for scene in (Scene(3, height=0.15, thickness=1), Scene(1, rise=0.12, thickness=1), Scene(0, thickness=1)):
        assert (render(scene) != clear).sum() >= 4
    # the default line is 2 pixels wide: the thin line dilated by a 2x2 square
    thick = render(Scene(2))
    assert (thick >= clear).all() and thick.sum() > 1.5 * clear.sum()


def test_generator_is_seeded_and_balanced():
    a, ya = generate(40, 5)
    b, yb = generate(40, 5)
    c, _ = generate(40, 6)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ya, yb)
    assert not np.array_equal(a, c)
    assert np.bincount(ya, minlength=4).tolist() == [10, 10, 10, 10]


def test_gymnasium_and_sb3_checkers():
    from gymnasium.utils.env_checker import check_env as gym_check
    from stable_baselines3.common.env_checker import check_env as sb3_check

    env = gym.make("irobotics/TerrainPatrol-v0", course_length=10)
    gym_check(env.unwrapped, skip_render_check=True)
    sb3_check(TerrainPatrolEnv(course_length=10), warn=True)


def test_rewards_and_crash_termination():
    env = TerrainPatrolEnv(course_length=5)
    obs, info = env.reset(seed=0)
    assert obs.shape == (19, 19) and obs.dtype == np.float32
    total, steps = 0.0, 0
    while True:
        right = RESPONSE[info["terrain_ahead"]]
        obs, r, term, trunc, info2 = env.step(right)
        assert r == 1.0 and info2["correct"] and not term
        total += r
        steps += 1
        info = info2
        if trunc:
            break
    assert steps == 5 and total == 5.0
    env = TerrainPatrolEnv(course_length=50)
    env.reset(seed=1)
    for _ in range(50):  # drive on blindly until the course has a wall or an obstacle
        _, r, term, trunc, info = env.step(0)
        if term:
            assert info["crash"] and r == -5.0
            break
    else:
        pytest.fail("no obstacle or corner in 50 segments")
    env.reset(seed=1)
    with pytest.raises(ValueError, match="action"):
        env.step(7)


def test_default_policy_and_class_probabilities():
    from irobotics.agents.fss_cnn import FSSCNNClassifier

    px, py = paper_set()
    clf = FSSCNNClassifier(CLASSES, seed=0)
    clf.fit_online(px, py)
    pol = ResponsePolicy(clf)
    acts = [pol.act(p.astype(np.float32)) for p in px]
    assert acts == [RESPONSE[CLASSES[k]] for k in clf.predict(px)]  # the fixed response table
    assert np.mean(np.array(acts) == [RESPONSE[CLASSES[k]] for k in py]) >= 10 / 12  # trained patterns are recalled
    np.testing.assert_array_equal(pol.act(px.astype(np.float32)), acts)  # batched
    env = ClassProbabilities(TerrainPatrolEnv(course_length=3), clf)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (4,) and abs(obs.sum() - 1) < 1e-5 and env.observation_space.contains(obs)
