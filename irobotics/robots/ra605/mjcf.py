"""HIWIN RA605 MuJoCo model, built with ``mujoco.MjSpec`` from the same parameters as the kinematics and dynamics.

Paper: Tsai, Chan, Lin, Tai, "EtherCAT-based impedance control and force compliance teaching of a 6-DOF
industrial robotic manipulator", iRobotics 2(3), 2019, Sections III, IV and VI.

Body frames sit at the joints (body i+1 at Tz(d_i) Tx(a_i) Rx(alpha_i) of body i), so the MuJoCo bodies
are the frames of the recursive Newton-Euler equations (eqs. 33-40).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from irobotics.robots.ra605.params import DEFAULT, N_JOINTS, ArmParams


# MuJoCo model
@dataclass(frozen=True)
class ContactSpec:
    """A spring-mounted platen: a load-cell block or a compliant surface (``f_e = K_e (x_e - z)``).

    The platen top sits at ``position`` (x, y, z of the top centre) when unloaded; it slides along z on a
    spring of ``stiffness`` (N/m) with ``damping`` (N s/m). The probe-platen contact itself is made
    stiff (``solref``), so the measured force is the spring's.
    """

    kind: str = "load_cell"  # "load_cell" or "surface"
    position: tuple = (0.45, 0.0, 0.25)
    stiffness: float = 5000.0
    damping: float = 50.0
    half_size: tuple = (0.05, 0.05, 0.02)
    mass: float = 0.5
    friction: float = 0.0  # probe-platen friction coefficient (0: frictionless, condim 1)
    solref: tuple = (0.002, 1.0)


def _inertial(body, mass: float, com, inertia) -> None:
    I = np.asarray(inertia, float)
    body.explicitinertial = True
    body.mass = float(mass)
    body.ipos = np.asarray(com, float)
    body.fullinertia = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]


def _rgba(text: str) -> list[float]:
    return [float(v) for v in text.split()]


def build_spec(params: ArmParams = DEFAULT, contact: ContactSpec | None = None, timestep: float = 0.001,
               frictionloss: bool = True):
    """The ``mujoco.MjSpec`` of the arm, from the same DH parameters and mass properties as the kinematics
    and dynamics. Torque-mode motors, joint limits, friction, a 6-axis F/T sensor at the flange and
    optionally a spring-mounted load cell or compliant surface (:class:`ContactSpec`)."""
    import mujoco

    if contact is not None and contact.kind not in ("load_cell", "surface"):
        raise ValueError(f"contact.kind: 'load_cell' or 'surface', got {contact.kind!r}")
    spec = mujoco.MjSpec()
    spec.modelname = "hiwin_ra605"
    spec.compiler.degree = True
    spec.compiler.autolimits = True
    spec.option.timestep = float(timestep)
    spec.option.gravity = [0.0, 0.0, -float(params.gravity)]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.visual.global_.offwidth, spec.visual.global_.offheight = 640, 480
    world = spec.worldbody
    world.add_light(pos=[0.5, -1.0, 2.0], dir=[-0.3, 0.5, -1.0])
    G = mujoco.mjtGeom
    world.add_geom(name="floor", type=G.mjGEOM_PLANE, size=[2.0, 2.0, 0.1], rgba=_rgba("0.85 0.85 0.85 1"),
                   contype=0, conaffinity=0)
    world.add_geom(name="pedestal", type=G.mjGEOM_CYLINDER, fromto=[0, 0, 0, 0, 0, 0.18], size=[0.11, 0, 0],
                   rgba=_rgba("0.4 0.4 0.4 1"), contype=0, conaffinity=0)

    links = params.link_inertials()
    segs = params.link_segments()
    colors = ["0.9 0.9 0.9 1", "0.95 0.55 0.1 1", "0.9 0.9 0.9 1", "0.95 0.55 0.1 1", "0.9 0.9 0.9 1", "0.3 0.3 0.3 1"]
    parent = world
    for i in range(N_JOINTS):
        if i == 0:
            pos, quat = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0)
        else:  # body i+1 at Tz(d_i) Tx(a_i) Rx(alpha_i) of body i
            al = params.alpha[i - 1]
            pos = (params.a[i - 1], 0.0, params.d[i - 1])
            quat = (math.cos(al / 2), math.sin(al / 2), 0.0, 0.0)
        body = parent.add_body(name=f"link{i + 1}", pos=list(pos), quat=list(quat))
        body.add_joint(name=f"j{i + 1}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1],
                       range=[params.lower_deg[i], params.upper_deg[i]], limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                       armature=params.armature[i], damping=params.damping[i],
                       frictionloss=params.friction[i] if frictionloss else 0.0)
        _inertial(body, *links[i])
        p0, p1 = segs[i]
        body.add_geom(type=G.mjGEOM_CAPSULE, fromto=[*p0, *p1], size=[params.radii[i] * 0.8, 0, 0],
                      rgba=_rgba(colors[i]), contype=0, conaffinity=0, group=1)
        parent = body
    flange = [params.a[5], 0.0, params.d[5]]
    parent.add_site(name="flange", pos=flange, size=[0.006, 0.005, 0.005], rgba=[1, 0, 0, 1])
    if params.tool_mass > 0:
        L, r = params.tool_length, params.tool_radius
        tool = parent.add_body(name="tool", pos=flange)
        _inertial(tool, *params.tool_inertial())
        tool.add_site(name="ft_sensor", pos=[0, 0, 0], size=[0.008, 0.005, 0.005], rgba=[0, 0, 1, 1])
        tool.add_site(name="tcp", pos=[0, 0, L], size=[0.004, 0.005, 0.005], rgba=[0, 1, 0, 1])
        tool.add_geom(name="probe_shaft", type=G.mjGEOM_CYLINDER, fromto=[0, 0, 0, 0, 0, L - r], size=[r * 0.6, 0, 0],
                      contype=0, conaffinity=0, rgba=_rgba("0.2 0.2 0.8 1"))
        mu = 0.0 if contact is None else contact.friction
        tool.add_geom(name="probe_tip", type=G.mjGEOM_SPHERE, pos=[0, 0, L - r], size=[r, 0, 0], contype=1,
                      conaffinity=1, condim=1 if mu == 0 else 3, friction=[mu, 0.005, 0.0001],
                      solref=list(contact.solref if contact else (0.002, 1.0)), rgba=_rgba("0.2 0.2 0.8 1"))
    if contact is not None:
        hx, hy, hz = contact.half_size
        x, y, z = contact.position
        pre = contact.mass * params.gravity / contact.stiffness  # spring preload: unloaded top at z
        color = "0.2 0.7 0.3 1" if contact.kind == "load_cell" else "0.6 0.6 0.9 0.8"
        platen = world.add_body(name="platen", pos=[x, y, z - hz])
        platen.add_joint(name="platen_z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1], stiffness=[contact.stiffness, 0, 0],
                         damping=[contact.damping, 0, 0], springref=pre)
        platen.add_geom(name="platen", type=G.mjGEOM_BOX, size=[hx, hy, hz], mass=contact.mass, contype=1, conaffinity=1,
                        condim=1 if contact.friction == 0 else 3, friction=[contact.friction, 0.005, 0.0001],
                        solref=list(contact.solref), rgba=_rgba(color))
        base_h = (z - 2 * hz - 0.02) / 2
        base = world.add_body(name="platen_base", pos=[x, y, base_h])
        base.add_geom(type=G.mjGEOM_BOX, size=[hx * 0.8, hy * 0.8, max(base_h, 0.005)], contype=0, conaffinity=0,
                      rgba=_rgba("0.3 0.3 0.3 1"))
    for i in range(N_JOINTS):
        act = spec.add_actuator(name=f"m{i + 1}", target=f"j{i + 1}", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_motor()
        act.gear = [1.0, 0, 0, 0, 0, 0]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [-params.torque_limit[i], params.torque_limit[i]]
    S, O = mujoco.mjtSensor, mujoco.mjtObj
    if params.tool_mass > 0:
        spec.add_sensor(name="ft_force", type=S.mjSENS_FORCE, objtype=O.mjOBJ_SITE, objname="ft_sensor")
        spec.add_sensor(name="ft_torque", type=S.mjSENS_TORQUE, objtype=O.mjOBJ_SITE, objname="ft_sensor")
    if contact is not None:
        spec.add_sensor(name="platen_z", type=S.mjSENS_JOINTPOS, objtype=O.mjOBJ_JOINT, objname="platen_z")
    return spec


def mjcf(params: ArmParams = DEFAULT, contact: ContactSpec | None = None, timestep: float = 0.001,
         frictionloss: bool = True) -> str:
    """The MJCF text of :func:`build_spec` (for other tools: Pinocchio, viewers)."""
    return build_spec(params, contact, timestep, frictionloss).to_xml()


def mujoco_model(params: ArmParams = DEFAULT, contact: ContactSpec | None = None, timestep: float = 0.001,
                 frictionloss: bool = True):
    """The compiled ``mujoco.MjModel`` of :func:`build_spec`. Arm joints are qpos[0:6]."""
    return build_spec(params, contact, timestep, frictionloss).compile()
