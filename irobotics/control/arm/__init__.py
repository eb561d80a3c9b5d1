"""Analytic controllers of the RA605 (Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019), usable without an env.

* :mod:`.pid` - joint PID + prefilter (eqs. 30-31), :func:`~.pid.joint_inertia`.
* :mod:`.impedance` - the impedance filter F(D) (eq. 24) and the PI kinematic impedance controller (eqs. 25-27).
* :mod:`.teaching` - the compliance-teaching torques of Section VI (Fig. 5).
"""

from irobotics.control.arm.impedance import ImpedanceFilter, PIImpedanceController
from irobotics.control.arm.pid import HOME, JointPID, PIDGains, joint_inertia
from irobotics.control.arm.teaching import TeachingController

__all__ = ["HOME", "ImpedanceFilter", "JointPID", "PIDGains", "PIImpedanceController", "TeachingController", "joint_inertia"]
