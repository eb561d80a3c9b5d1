"""The prior-relative reward of the omni residual env (env.reward_relative): the analytic priors alone score exactly
zero, an episode's error term is reward_error x I0 x (ISE / ISE_prior - 1) against an independent rollout of both
controllers, the evaluation rollouts do not depend on it, and bad values are one-line config errors."""

import numpy as np
import pytest

from irobotics.envs.omni import metrics as M
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import eval_conditions
from irobotics.envs.omni.sim import ClosedLoop, rollout
from irobotics.errors import ConfigError

PRIORS = dict(residual_hold="foh", dhat_lead=0.6, dhat_gains=[0.3, 0.2], residual_prior=0.2, residual_soften=0.7,
              residual_soft_boundary=0.2, residual_kp=0.7, obs_disturbance="tracked", residual_filter=0.1)
SEEDS = [500_000 + i for i in range(6)]


def _cfg(**kw):
    return OmniConfig(**{"family": "unmodelled", "reward_relative": 0.4, **PRIORS, **kw})


def _returns(cfg, cond, action) -> np.ndarray:
    loop = ClosedLoop(cfg)
    loop.reset(cond)
    total = np.zeros(cond.n)
    while not loop.done:
        _, r = loop.step(action(loop))
        total += r
    return total


def test_the_priors_alone_score_zero_at_every_step():
    cfg = _cfg()
    cond = eval_conditions(cfg, "regulation", SEEDS)
    loop = ClosedLoop(cfg)
    loop.reset(cond)
    while not loop.done:
        _, r = loop.step(np.zeros((cond.n, 3)))
        np.testing.assert_array_equal(r, 0.0)


@pytest.mark.slow
def test_episode_error_term_is_the_ratio_to_the_priors():
    """Effort, smoothness and TV weights off: the return is -reward_error I0 (ISE / ISE_prior - 1) per robot, with
    both ISEs from independent evaluation rollouts (the published metric of eq. 31)."""
    cfg = _cfg(reward_effort=0.0, reward_smooth=0.0, reward_tv=0.0)
    cond = eval_conditions(cfg, "tracking", SEEDS)
    act = np.tile([0.3, -0.2, 0.1], (cond.n, 1))
    ret = _returns(cfg, cond, lambda loop: act)
    ise = M.summarize(rollout(cfg, cond, "smc", policy=lambda o: act), cfg.dt)["ise"]
    ise_prior = M.summarize(rollout(cfg, cond, "smc", policy=lambda o: np.zeros((len(o), 3))), cfg.dt)["ise"]
    w = 0.4 / np.maximum(ise_prior, 0.04)
    np.testing.assert_allclose(ret, -cfg.reward_error * w * (ise - ise_prior), rtol=1e-9, atol=1e-12)
    assert np.all(np.abs(ret) > 1e-3) and ret.mean() < 0  # not the priors: a constant offset does worse on average
    # the relative reward is the absolute one shifted by an action-independent baseline and rescaled per robot
    absolute = _returns(_cfg(reward_effort=0.0, reward_smooth=0.0, reward_tv=0.0, reward_relative=0.0), cond, lambda loop: act)
    np.testing.assert_allclose(absolute, -cfg.reward_error * ise, rtol=1e-9)


def test_rollouts_do_not_depend_on_it():
    cond = eval_conditions(_cfg(), "regulation", SEEDS[:3])
    pol = lambda o: np.tanh(o[:, 0:3])  # noqa: E731
    a = rollout(_cfg(), cond, "smc", policy=pol)
    b = rollout(_cfg(reward_relative=0.0), cond, "smc", policy=pol)
    for k in ("v", "u"):
        np.testing.assert_array_equal(a[k], b[k])


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
def test_bad_values_are_config_errors(bad):
    with pytest.raises(ConfigError, match="env.reward_relative"):
        OmniConfig(reward_relative=bad)
