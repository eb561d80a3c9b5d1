"""The scripted tour: every room of the house, in the cycle (0,0) -> (1,0) -> (2,0) -> (2,1) -> (1,1) -> (0,1)
-> (0,0) through the doors, a full turn on the spot at the centre of every room, and back into the first
room, past its start and on into the second room again (the loop that loop closure has to find).

The base follows the waypoints with a turn-then-drive controller (turn on the spot while the heading error
exceeds ``turn_in_place`` rad, else drive at ``v`` with a proportional heading correction); every command is
saturated by the wheel-speed limit of :class:`irobotics.robots.diff_drive.kinematics.DiffDrive` and integrated
exactly over one camera period ``dt``. Returns the base poses (x, y, yaw) at the frame times.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irobotics.envs.house.layout import TOUR_CYCLE, House
from irobotics.robots.diff_drive.kinematics import DiffDrive


@dataclass(frozen=True)
class TourConfig:
    v: float = 0.35  # m/s (Table XII: 0.2-0.8)
    omega_max: float = 0.6  # rad/s
    dt: float = 0.1  # camera period, s
    turn_in_place: float = 0.35  # rad
    spin_rooms: tuple = (0, 1, 2, 3, 4, 5)  # rooms of the cycle (by position) where the robot turns 360 deg
    door_offset: float = 0.8  # waypoints this far on either side of a door, m
    rooms: int = 6  # rooms visited before returning (<= 6; a shorter tour for tests)
    return_legs: int = 3  # waypoints of the first leg driven again after the return (3: into the second room)


def waypoints(house: House, cfg: TourConfig) -> list[tuple[str, np.ndarray]]:
    """("go", xy) and ("spin", xy) steps of the tour."""
    cycle = list(TOUR_CYCLE[: cfg.rooms]) + [TOUR_CYCLE[0]]
    steps: list[tuple[str, np.ndarray]] = []
    start = house.room(cycle[0]).center
    for k in range(len(cycle) - 1):
        a, b = cycle[k], cycle[k + 1]
        c = house.room(a).center
        steps.append(("go", c))
        if k in cfg.spin_rooms:
            steps.append(("spin", c))
        if a == b:
            continue
        d = house.door_between(a, b) if tuple(a) != tuple(b) else None
        if d is None:
            continue
        steps.append(("go", d.center - d.normal * cfg.door_offset))
        steps.append(("go", d.center + d.normal * cfg.door_offset))
    first_leg = []  # drive on past the start along the first leg, over ground already seen
    for kind, xy in steps[1:]:
        if kind == "go":
            first_leg.append(("go", xy))
            if np.allclose(xy, house.room(cycle[1]).center):
                break
    steps.append(("go", start))
    return steps + first_leg[: cfg.return_legs]


def run_tour(house: House, cfg: TourConfig = TourConfig(), robot: DiffDrive = DiffDrive(), max_steps: int = 100_000):
    """Base poses (N, 3) and commands (N, 2) of the tour, one per camera frame."""
    steps = waypoints(house, cfg)
    start = steps[0][1]
    first_go = next(xy for kind, xy in steps[1:] if kind == "go")
    pose = np.array([start[0], start[1], np.arctan2(first_go[1] - start[1], first_go[0] - start[0])])
    poses, cmds = [pose.copy()], []

    def advance(v, w):
        nonlocal pose
        pose = robot.step(pose, v, w, cfg.dt)
        poses.append(pose.copy())
        cmds.append((v, w))

    for kind, xy in steps[1:]:
        if kind == "spin":
            turned, w = 0.0, cfg.omega_max
            while turned < 2 * np.pi - 1e-9:
                dw = min(w, (2 * np.pi - turned) / cfg.dt)
                advance(0.0, dw)
                turned += dw * cfg.dt
            continue
        while len(poses) < max_steps:
            delta = xy - pose[:2]
            dist = float(np.linalg.norm(delta))
            if dist < 0.05:
                break
            err = float(np.arctan2(np.sin(np.arctan2(delta[1], delta[0]) - pose[2]), np.cos(np.arctan2(delta[1], delta[0]) - pose[2])))
            if abs(err) > cfg.turn_in_place:
                advance(0.0, float(np.clip(err / cfg.dt, -cfg.omega_max, cfg.omega_max)))
            else:
                v = min(cfg.v, dist / cfg.dt)
                advance(v, float(np.clip(2.0 * err, -cfg.omega_max, cfg.omega_max)))
    cmds.append((0.0, 0.0))
    return np.array(poses), np.array(cmds)


def path_length(poses: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1).sum())
