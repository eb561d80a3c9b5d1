"""Contact the RA605 controller does not know: seeded mismatch conditions for the force and surface scenarios.

The controllers keep the nominal values of the env config (stiffness, damping, surface pose, tool mass, an
unbiased F/T sensor); a :class:`Condition` is what the episode really runs on. Ranges (env config, ``mm_*``):

* environment stiffness ``K_e``: log-uniform over ``mm_stiffness`` (default 1-20 kN/m, more than a decade);
* environment damping: the nominal damping times a log-uniform factor over ``mm_damping``;
* surface tilt: a uniform angle in ``[0, mm_tilt_deg]`` about a uniformly drawn horizontal axis;
* surface height offset: uniform in ``+- mm_offset_mm``;
* probe-surface friction coefficient: uniform over ``mm_friction``;
* tool payload (unmodelled mass at the tool's centre of mass): uniform over ``mm_payload_kg``;
* F/T force bias: uniform in ``+- mm_ft_bias_N`` per sensor axis; white F/T noise of standard deviation uniform
  over ``mm_ft_noise_N`` per axis and sample (1 kHz), from the condition's own ``noise_seed``;
* joint friction: each joint's Coulomb friction (0.3 N m nominal) times a uniform factor over ``mm_joint_friction``.

Condition ``i`` of a set seeded ``s`` is drawn by ``numpy.random.default_rng(s + i)``
(:func:`conditions_from_seeds`), so a condition is a function of its seed alone. Evaluation seeds are
``eval.seed`` + i (held out, >= 1,000,000 by default); the gain search of the analytic baseline uses the dev
seeds 500,000 + i; training draws from the run seed's generator (< 1,000,000).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from irobotics.robots.ra605 import DEFAULT, ArmParams

DEV_SEED_BASE = 500_000


@dataclass(frozen=True)
class Condition:
    stiffness: float  # N/m
    damping: float  # N s/m
    tilt: tuple = (0.0, 0.0)  # rotation of the platen about base x and y (rad)
    offset: float = 0.0  # m, unloaded surface height minus the nominal one
    friction: float = 0.0  # probe-surface Coulomb coefficient
    payload: float = 0.0  # kg at the tool's centre of mass, unknown to the controller
    ft_bias: tuple = (0.0, 0.0, 0.0)  # N, sensor frame
    ft_noise: float = 0.0  # N, standard deviation per axis and sample
    joint_friction: tuple = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0)  # factor on the nominal joint friction
    noise_seed: int = 0

    def as_dict(self) -> dict:
        return asdict(self)


def nominal(config) -> Condition:
    """The condition the controller assumes (no mismatch)."""
    K, c = _nominal_contact(config)
    return Condition(stiffness=K, damping=c, friction=getattr(config, "surface_friction", 0.0))


def _nominal_contact(config) -> tuple[float, float]:
    if hasattr(config, "cell_stiffness"):
        return float(config.cell_stiffness), float(config.cell_damping)
    return float(config.surface_stiffness), float(config.surface_damping)


def draw(rng: np.random.Generator, config) -> Condition:
    """One condition from the ranges of ``config`` (an :class:`~irobotics.envs.arm.config.ContactCommon`)."""
    _, c_nom = _nominal_contact(config)
    lo, hi = config.mm_stiffness
    K = math.exp(rng.uniform(math.log(lo), math.log(hi)))
    dlo, dhi = config.mm_damping
    damping = c_nom * math.exp(rng.uniform(math.log(dlo), math.log(dhi)))
    ang = rng.uniform(0.0, math.radians(config.mm_tilt_deg))
    axis = rng.uniform(0.0, 2 * math.pi)
    offset = rng.uniform(-1.0, 1.0) * config.mm_offset_mm * 1e-3
    mu = rng.uniform(*config.mm_friction)
    payload = rng.uniform(*config.mm_payload_kg)
    bias = tuple(float(b) for b in rng.uniform(-1.0, 1.0, 3) * config.mm_ft_bias_N)
    noise = rng.uniform(*config.mm_ft_noise_N)
    jf = tuple(float(v) for v in rng.uniform(*config.mm_joint_friction, 6))
    seed = int(rng.integers(0, 2**31 - 1))
    return Condition(stiffness=float(K), damping=float(damping), tilt=(float(ang * math.cos(axis)), float(ang * math.sin(axis))),
                     offset=float(offset), friction=float(mu), payload=float(payload), ft_bias=bias, ft_noise=float(noise),
                     joint_friction=jf, noise_seed=seed)


def conditions_from_seeds(config, seeds) -> list[Condition]:
    """Condition i from ``default_rng(seeds[i])``."""
    return [draw(np.random.default_rng(int(s)), config) for s in seeds]


@dataclass
class ModelHandles:
    """Indices into an arm model with a platen, and the nominal values a condition is applied against."""

    platen_body: int
    platen_joint: int
    platen_dof: int
    platen_geom: int
    tip_geom: int
    tool_body: int
    pos0: np.ndarray
    quat0: np.ndarray
    tool_mass0: float
    tool_inertia0: np.ndarray
    frictionloss0: np.ndarray
    platen_mass: float
    gravity: float
    extra: dict = field(default_factory=dict)

    @classmethod
    def of(cls, model, params: ArmParams = DEFAULT) -> "ModelHandles":
        b = model.body("platen").id
        j = model.joint("platen_z").id
        tool = model.body("tool").id
        return cls(platen_body=b, platen_joint=j, platen_dof=int(model.jnt_dofadr[j]), platen_geom=model.geom("platen").id,
                   tip_geom=model.geom("probe_tip").id, tool_body=tool, pos0=model.body_pos[b].copy(),
                   quat0=model.body_quat[b].copy(), tool_mass0=float(model.body_mass[tool]),
                   tool_inertia0=model.body_inertia[tool].copy(), frictionloss0=model.dof_frictionloss[:6].copy(),
                   platen_mass=float(model.body_mass[b]), gravity=float(params.gravity))


def _quat_xy(ax: float, ay: float) -> np.ndarray:
    """Quaternion (w, x, y, z) of Ry(ay) Rx(ax)."""
    cx, sx, cy, sy = math.cos(ax / 2), math.sin(ax / 2), math.cos(ay / 2), math.sin(ay / 2)
    qx = np.array([cx, sx, 0.0, 0.0])
    qy = np.array([cy, 0.0, sy, 0.0])
    w1, x1, y1, z1 = qy
    w2, x2, y2, z2 = qx
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def apply(model, h: ModelHandles, cond: Condition) -> None:
    """Write ``cond`` into ``model`` (absolute values against the nominal ones in ``h``; idempotent).

    The platen tilts about its top centre, so the contact point under the probe stays at the nominal (x, y).
    """
    q = _quat_xy(*cond.tilt)
    model.body_quat[h.platen_body] = q
    # the body origin sits half_size_z below the top centre: rotate that lever so the top centre stays put
    hz = float(model.geom_size[h.platen_geom][2])
    w, x, y, z = q
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    top = h.pos0 + np.array([0.0, 0.0, hz])
    model.body_pos[h.platen_body] = top - R @ np.array([0.0, 0.0, hz]) + np.array([0.0, 0.0, cond.offset])
    model.jnt_stiffness[h.platen_joint] = cond.stiffness
    model.dof_damping[h.platen_dof] = cond.damping
    # spring preload so the unloaded top stays where the condition puts it (gravity along the tilted axis ~ cos)
    model.qpos_spring[model.jnt_qposadr[h.platen_joint]] = h.platen_mass * h.gravity * R[2, 2] / cond.stiffness
    mu = cond.friction
    for g in (h.platen_geom, h.tip_geom):
        model.geom_condim[g] = 1 if mu == 0 else 3
        model.geom_friction[g, 0] = mu
    m = h.tool_mass0 + cond.payload
    model.body_mass[h.tool_body] = m
    model.body_inertia[h.tool_body] = h.tool_inertia0 * (m / h.tool_mass0)
    model.dof_frictionloss[:6] = h.frictionloss0 * np.asarray(cond.joint_friction)


def ft_noise(cond: Condition, steps: int) -> np.ndarray:
    """(steps, 3) F/T force noise of one episode (from the condition's own seed)."""
    if cond.ft_noise == 0:
        return np.zeros((steps, 3))
    return np.random.default_rng(cond.noise_seed).normal(0.0, cond.ft_noise, (steps, 3))


def platen_force(model, data, h: ModelHandles) -> float:
    """Force the spring carries beyond the platen's weight (N, positive pressing): ``-K_e q`` with the preload of
    :func:`apply`, the true contact force of the condition."""
    j = h.platen_joint
    return float(-data.qpos[model.jnt_qposadr[j]] * model.jnt_stiffness[j])
