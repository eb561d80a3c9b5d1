"""The unmodelled-effects family of the omni robot (env.family=unmodelled, irobotics/robots/omni/effects.py): the
sampler is seeded and keeps to its ranges, every effect at zero is the nominal family step for step, the delay line
is an exact shift, the default stays the nominal family, and bad ranges are one-line config errors."""

import numpy as np
import pytest

from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.envs import OmniResidualEnv
from irobotics.envs.omni.scenarios import draw_effects, eval_conditions, train_conditions
from irobotics.envs.omni.sim import rollout
from irobotics.errors import ConfigError
from irobotics.robots.omni.effects import Effects, EffectsState

RANGES = ("delay", "slip", "payload", "com", "viscous", "coulomb")
ZERO = {f"unmodelled_{k}": [0.0, 0.0] for k in RANGES}
PRIORS = dict(residual_hold="foh", dhat_lead=0.6, dhat_gains=[0.3, 0.2], residual_prior=0.2, residual_soften=0.7,
              residual_soft_boundary=0.2, residual_kp=0.7, obs_disturbance="tracked")


def test_sampler_is_seeded_and_respects_its_ranges():
    cfg = OmniConfig(family="unmodelled")
    a = [draw_effects(np.random.default_rng(s), cfg) for s in range(300)]
    b = [draw_effects(np.random.default_rng(s), cfg) for s in range(300)]
    e, e2 = Effects.cat(a), Effects.cat(b)
    for k in ("delay", "slip", "payload", "com", "viscous", "coulomb"):
        np.testing.assert_array_equal(getattr(e, k), getattr(e2, k))
    assert not np.array_equal(e.delay[:150], e.delay[150:])
    for k, x in (("delay", e.delay), ("slip", e.slip), ("payload", e.payload), ("com", np.hypot(*e.com.T)),
                 ("viscous", e.viscous), ("coulomb", e.coulomb)):
        lo, hi = getattr(cfg, f"unmodelled_{k}")
        assert x.min() >= lo and x.max() <= hi, k
        assert x.max() - x.min() > 0.8 * (hi - lo), k  # the range is covered, not a corner of it
    assert 0.01 <= e.delay.min() and e.delay.max() <= 0.03
    # a narrower range is respected too, and the held-out set follows its seeds
    narrow = OmniConfig(family="unmodelled", unmodelled_delay=[0.02, 0.025], unmodelled_slip=[0.1, 0.1])
    c1 = eval_conditions(narrow, "tracking", [7, 8, 9])
    c2 = eval_conditions(narrow, "tracking", [7, 8, 9])
    np.testing.assert_array_equal(c1.effects.delay, c2.effects.delay)
    assert np.all((c1.effects.delay >= 0.02) & (c1.effects.delay <= 0.025)) and np.all(c1.effects.slip == 0.1)


def test_default_family_is_nominal():
    cfg = OmniConfig()
    assert cfg.family == "nominal"
    assert eval_conditions(cfg, "regulation", [1, 2]).effects is None
    assert train_conditions(cfg, np.random.default_rng(0), 3).effects is None


@pytest.mark.parametrize("scenario", ["regulation", "tracking"])
def test_zero_effects_equal_nominal_step_for_step(scenario):
    nom = OmniConfig(duration=2.0, **PRIORS)
    unm = OmniConfig(duration=2.0, family="unmodelled", **ZERO, **PRIORS)
    seeds = [1_000_000 + i for i in range(4)]
    cn, cu = eval_conditions(nom, scenario, seeds), eval_conditions(unm, scenario, seeds)
    assert cn.effects is None and cu.effects is not None
    zero = lambda o: np.zeros((len(o), 3))  # noqa: E731  (the priors alone: smc_prior)
    wave = lambda o: 0.5 * np.tanh(o[:, :3])  # noqa: E731  (a state-dependent residual)
    for base, pol in (("smc", None), ("smc", zero), ("smc", wave), ("pdc", None)):
        tn, tu = rollout(nom, cn, base, policy=pol), rollout(unm, cu, base, policy=pol)
        for k in ("v", "u", "p"):
            np.testing.assert_array_equal(tn[k], tu[k])
    # with the default ranges the same conditions behave differently (the effects act)
    full = OmniConfig(duration=2.0, family="unmodelled", **PRIORS)
    tf = rollout(full, eval_conditions(full, scenario, seeds), "smc")
    assert np.abs(tf["v"] - rollout(nom, cn, "smc")["v"]).max() > 1e-3


def test_zero_effects_env_equals_nominal_env():
    a = OmniResidualEnv(duration=1.0)
    b = OmniResidualEnv(duration=1.0, family="unmodelled", **ZERO)
    oa, _ = a.reset(seed=5)
    ob, _ = b.reset(seed=5)
    np.testing.assert_array_equal(oa, ob)
    rng = np.random.default_rng(0)
    for _ in range(20):
        act = rng.uniform(-1, 1, 3)
        ra, rb = a.step(act), b.step(act)
        np.testing.assert_array_equal(ra[0], rb[0])
        assert ra[1] == rb[1]


def test_delay_line_is_a_shift():
    e = Effects.zero(2)
    e.delay[:] = [0.02, 0.015]
    st = EffectsState(e, dt=0.01)
    cmds = np.random.default_rng(1).normal(size=(8, 2, 3))
    out = np.array([st.input(u) for u in cmds])
    np.testing.assert_allclose(out[2:, 0], cmds[:-2, 0], rtol=0, atol=1e-12)  # 20 ms = two periods late
    np.testing.assert_allclose(out[:2, 0], 0.0)
    np.testing.assert_allclose(out[2:, 1], 0.5 * (cmds[1:-1, 1] + cmds[:-2, 1]), atol=1e-12)  # 15 ms: halfway


def test_slip_and_payload_reduce_the_applied_input():
    e = Effects.zero(1)
    e.slip[0], e.payload[0] = 0.3, 0.25
    u = np.array([[4.0, -0.01, 2.0]])
    ue = EffectsState(e, dt=0.01).input(u)
    np.testing.assert_allclose(ue[0, 2], 2.0 * (1 - 0.3 * np.tanh(2.0)))
    np.testing.assert_allclose(ue[0, 0], 4.0 * (1 - 0.3 * np.tanh(4.0)) / 1.25)
    assert abs(ue[0, 1] / -0.01 * 1.25 - 1) < 5e-3  # small commands barely slip


@pytest.mark.parametrize("kw, field", [(dict(family="other"), "env.family"),
                                       (dict(unmodelled_delay=[0.03, 0.01]), "env.unmodelled_delay"),
                                       (dict(unmodelled_slip=[-0.1, 0.2]), "env.unmodelled_slip"),
                                       (dict(unmodelled_com=[0.0]), "env.unmodelled_com"),
                                       (dict(unmodelled_viscous=[0.0, float("nan")]), "env.unmodelled_viscous")])
def test_bad_family_config(kw, field):
    with pytest.raises(ConfigError, match=field):
        OmniConfig(**kw)
