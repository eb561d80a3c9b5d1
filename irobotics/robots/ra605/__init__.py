"""HIWIN RA605 (Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019): the arm as data and math, usable without an env.

* :mod:`.params` - DH table, limits, masses and estimated mass properties (Table 1).
* :mod:`.kinematics` - forward kinematics (eqs. 1-2), ZXZ Euler angles (eqs. 3-4), analytic IK (eqs. 6-22).
* :mod:`.dynamics` - recursive Newton-Euler inverse / inward dynamics, gravity, friction (eqs. 32-40).
* :mod:`.mjcf` - the MuJoCo model, built with ``mujoco.MjSpec`` from the same parameters.

``from irobotics.robots import ra605; ra605.fk(q)`` reaches every public function.
"""

from irobotics.robots.ra605.dynamics import friction, gravity, inverse_dynamics, inverse_dynamics_scalar, inward_dynamics, mass_matrix
from irobotics.robots.ra605.kinematics import (
                                             TOL_ELBOW,
                                             TOL_ORTHO,
                                             TOL_SHOULDER,
                                             TOL_WRIST,
                                             closest_branch,
                                             euler_zxz,
                                             euler_zxz_matrix,
                                             fk,
                                             fk_scalar,
                                             flange_to_tcp,
                                             ik,
                                             ik_single,
                                             pose,
                                             tcp_to_flange,
)
from irobotics.robots.ra605.mjcf import ContactSpec, build_spec, mjcf, mujoco_model
from irobotics.robots.ra605.params import BARE, DEFAULT, DEG, N_BRANCHES, N_JOINTS, ArmParams, IKError, JointLimitError, check_joint_limits, within_limits

__all__ = ["ArmParams", "BARE", "ContactSpec", "DEFAULT", "DEG", "IKError", "JointLimitError", "N_BRANCHES", "N_JOINTS",
           "TOL_ELBOW", "TOL_ORTHO", "TOL_SHOULDER", "TOL_WRIST", "build_spec", "check_joint_limits", "closest_branch",
           "euler_zxz", "euler_zxz_matrix", "fk", "fk_scalar", "flange_to_tcp", "friction", "gravity", "ik", "ik_single",
           "inverse_dynamics", "inverse_dynamics_scalar", "inward_dynamics", "mass_matrix", "mjcf", "mujoco_model", "pose",
           "tcp_to_flange", "within_limits"]
