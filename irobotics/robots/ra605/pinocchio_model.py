"""The RA605 as a Pinocchio model, built from :class:`~irobotics.robots.ra605.params.ArmParams` directly.

Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019, Table 1 (DH) and Section VI (masses). The frames are those of
the MuJoCo model (:mod:`.mjcf`): body i+1 at Tz(d_i) Tx(a_i) Rx(alpha_i) of body i, each joint a rotation
about its body's z axis; the tool is a fixed body at the flange; rotor inertia is Pinocchio's
``armature``. Built at full double precision, it is an independent oracle of the recursive Newton-Euler
code (:mod:`.dynamics`) and a ready model for users of Pinocchio. Needs the ``pin`` package.
"""

from __future__ import annotations

import math

import numpy as np

from irobotics.robots.ra605.params import DEFAULT, N_JOINTS, ArmParams


def pinocchio_model(params: ArmParams = DEFAULT):
    """A ``pinocchio.Model`` of the arm (six revolute joints, tool merged at the flange)."""
    import pinocchio as pin

    model = pin.Model()
    model.name = "hiwin_ra605"
    model.gravity = pin.Motion(np.array([0.0, 0.0, -params.gravity, 0.0, 0.0, 0.0]))
    parent = 0
    for i, (mass, com, inertia) in enumerate(params.link_inertials()):
        if i == 0:
            placement = pin.SE3.Identity()
        else:
            al = params.alpha[i - 1]
            rot = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(al), -math.sin(al)], [0.0, math.sin(al), math.cos(al)]])
            placement = pin.SE3(rot, np.array([params.a[i - 1], 0.0, params.d[i - 1]]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{i + 1}")
        model.appendBodyToJoint(parent, pin.Inertia(float(mass), np.asarray(com, float), np.asarray(inertia, float)),
                                pin.SE3.Identity())
    if params.tool_mass > 0:
        mt, ct, it = params.tool_inertial()
        flange = pin.SE3(np.eye(3), np.array([params.a[5], 0.0, params.d[5]]))
        model.appendBodyToJoint(parent, pin.Inertia(float(mt), np.asarray(ct, float), np.asarray(it, float)), flange)
    model.armature = np.asarray(params.armature[:N_JOINTS], float)
    return model
