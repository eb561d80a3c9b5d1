"""Replay of a taught RA605 path (Tsai et al., iRobotics 2(3), 2019, Section VIII-B): the recorded joint targets
are tracked by the joint PID with prefilter (eqs. 30-31) in MuJoCo at 1 kHz, linearly interpolated between the
recorded frames; the replayed tip path is returned for comparison with the taught one.
"""

from __future__ import annotations

import mujoco
import numpy as np

from irobotics.control.arm import JointPID, PIDGains, joint_inertia
from irobotics.robots import ra605


def replay(actions: np.ndarray, fps: int, q0=None, dt: float = 0.001, wn: float = 60.0, zeta: float = 1.0,
           settle: float = 0.5) -> dict[str, np.ndarray]:
    """Track recorded joint targets with the joint PID (eqs. 30-31) in MuJoCo; returns per-frame q and tip."""
    actions = np.asarray(actions, float)
    if actions.ndim != 2 or actions.shape[1] != 6 or not np.all(np.isfinite(actions)):
        raise ValueError(f"actions: expected finite (T, 6), got {actions.shape}")
    params = ra605.DEFAULT
    model = ra605.mujoco_model(params, None, timestep=dt)
    data = mujoco.MjData(model)
    q0 = actions[0] if q0 is None else np.asarray(q0, float)
    data.qpos[:6] = q0
    mujoco.mj_forward(model, data)
    pid = JointPID(PIDGains.design(joint_inertia(q0, params), params.damping, wn, zeta), dt, params)
    pid.reset(q0)
    stride = int(round(1.0 / (dt * fps)))
    qs, tips = [], []
    prev = q0
    for k in range(len(actions)):
        for s in range(stride):
            target = prev + (actions[k] - prev) * (s + 1) / stride
            data.ctrl[:6] = pid.torque(target, data.qpos[:6].copy(), data.qvel[:6].copy())
            mujoco.mj_step(model, data)
        prev = actions[k]
        q = data.qpos[:6].copy()
        T = ra605.fk_scalar(q, params)
        qs.append(q)
        tips.append(T[:3, 3] + params.tool_length * T[:3, 2])
    for _ in range(int(settle / dt)):
        data.ctrl[:6] = pid.torque(actions[-1], data.qpos[:6].copy(), data.qvel[:6].copy())
        mujoco.mj_step(model, data)
    T = ra605.fk_scalar(data.qpos[:6], params)
    return {"q": np.asarray(qs), "tcp": np.asarray(tips), "final_tcp": T[:3, 3] + params.tool_length * T[:3, 2]}
