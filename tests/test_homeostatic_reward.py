"""Eqs. (2)-(5) of Wu et al. (2019) on hand-computed cases."""

import numpy as np
import pytest

from irobotics.envs.homeostatic.metrics import is_secure, robot_secure_rate
from irobotics.envs.homeostatic.mood import is_positive, mood_label, mood_value
from irobotics.envs.homeostatic.reward import external_reward, internal_reward

LOWER = np.full(6, 0.4)
UPPER = np.full(6, 0.6)
KAPPA, LAM = 0.5, -0.7


def reward(m_prev, m, target, nu=3):
    return internal_reward(np.asarray([m_prev], float), np.asarray([m], float), np.asarray([target]), LOWER, UPPER, KAPPA, LAM, nu)[0]


def test_paper_worked_example_gives_0_9_kappa():
    m = [0.5] * 6
    assert reward(m, m, target=2) == pytest.approx(0.9 * KAPPA)


def test_acting_on_a_motivation_that_was_above_its_range_is_rewarded_even_if_still_high():
    prev, after = [0.5] * 6, [0.5] * 6
    prev[0], after[0] = 0.8, 0.7  # was above 0.6, still above after the action
    assert reward(prev, after, target=0) == pytest.approx(KAPPA * (1 + 0.7 - 0.6))


def test_over_satisfying_an_in_range_motivation_is_punished_with_lambda():
    prev, after = [0.5] * 6, [0.5] * 6
    after[3] = 0.1  # pushed below the lower bound
    assert reward(prev, after, target=3) == pytest.approx(LAM * (1 - (0.1 - 0.6)))
    assert reward(prev, after, target=3) < 0


def test_standing_by_rewards_depend_on_nu():
    m = [0.5, 0.5, 0.5, 0.5, 0.9, 0.1]  # four motivations in range
    assert reward(m, m, target=-1, nu=3) == 1.0  # 4 > 3
    assert reward(m, m, target=-1, nu=4) == -1.0  # 4 > 4 fails
    assert reward([0.5] * 6, [0.5] * 6, target=-1, nu=5) == 1.0


def test_range_bounds_are_inclusive():
    m = [0.4, 0.6, 0.5, 0.5, 0.5, 0.5]
    assert reward(m, m, target=-1, nu=5) == 1.0


def test_external_reward_eq3():
    u = np.array([0.05, 0.25, 0.9, 0.05])
    r = external_reward(u, np.full(4, 0.1), np.full(4, 0.2), np.array([True, True, True, False]))
    np.testing.assert_array_equal(r, [1.0, -1.0, 0.0, 0.0])


def test_rsr_on_hand_made_traces():
    secure = [0.1] * 6
    insecure = [0.1, 0.95, 0.1, 0.1, 0.1, 0.1]
    trace = np.array([secure, secure, insecure, secure])
    assert robot_secure_rate(trace) == 0.75
    assert robot_secure_rate(np.array([secure] * 5)) == 1.0
    assert robot_secure_rate(np.array([[0.9] * 6])) == 0.0  # 0.9 itself is insecure: d < 0.9 is required
    assert is_secure(np.array([0.8999] * 6))
    with pytest.raises(ValueError, match="shape"):
        robot_secure_rate(np.zeros((3, 5)))


def test_mood_threshold_and_formula():
    w = [0.5, 0.5, 0.0, 0.0, 0.0, 0.0]  # halving and doubling are exact in binary floating point
    d = np.full(6, 0.44)
    v = mood_value(d, encouraged=0.0, emotion=0.0, weights=w, mu=0.2, epsilon=0.1)
    assert v == pytest.approx(0.44)
    assert is_positive(v, 0.44) and mood_label(v, 0.44) == "positive"  # v <= eta is positive
    assert mood_label(0.4401, 0.44) == "negative"
    # encouragement lowers v by mu, a happy human raises it by epsilon (the robot teases)
    assert mood_value(d, 1.0, 0.0, w, 0.2, 0.1) == pytest.approx(0.24)
    assert mood_value(d, 0.0, 1.0, w, 0.2, 0.1) == pytest.approx(0.54)
