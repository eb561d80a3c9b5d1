"""Frontier-exploration baseline for ``irobotics/HouseExplore-v0`` (Yamauchi, CIRA 1997): drive to the nearest
frontier -- a known free cell next to an unknown one -- along the shortest path through known free space kept
``clearance`` m away from obstacles (breadth-first wavefront on the grid), with a turn-then-drive controller on
a look-ahead point of the path. Replans when the goal is reached or stops being a frontier, or every
``replan_every`` steps; spins on the spot when no frontier is reachable. A step that did not move the robot
although it drove forward (a bump against something the map does not show yet) marks the spot ahead as blocked
for the planner."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

_N8 = np.ones((3, 3), bool)


class FrontierExplorer:
    def __init__(self, resolution: float, origin, v_max: float = 0.4, omega_max: float = 1.0, clearance: float = 0.25,
                 min_frontier: int = 4, replan_every: int = 8, lookahead: float = 0.4):
        self.res, self.origin = resolution, np.asarray(origin, dtype=float)
        self.v_max, self.omega_max = v_max, omega_max
        self.clear_cells = int(np.ceil(clearance / resolution))
        self.min_frontier, self.replan_every, self.lookahead = min_frontier, replan_every, lookahead
        self.path: list[np.ndarray] = []
        self.goal: tuple[int, int] | None = None
        self.steps = 0
        self.virtual: set[tuple[int, int]] = set()  # cells found blocked by bumping (obstacles the map lacks)
        self.last_pose: np.ndarray | None = None
        self.last_v = 0.0

    def _cell(self, xy):
        return int((xy[1] - self.origin[1]) / self.res), int((xy[0] - self.origin[0]) / self.res)

    def _xy(self, ij):
        return self.origin + (np.array([ij[1], ij[0]]) + 0.5) * self.res

    def frontiers(self, codes: np.ndarray) -> np.ndarray:
        free, unknown = codes == 1, codes == 0
        f = free & ndimage.binary_dilation(unknown, _N8)
        lab, n = ndimage.label(f, _N8)
        if n == 0:
            return f
        sizes = ndimage.sum(f, lab, index=np.arange(1, n + 1))
        return np.isin(lab, 1 + np.nonzero(sizes >= self.min_frontier)[0])

    def plan(self, codes: np.ndarray, pose) -> None:
        yy, xx = np.mgrid[-self.clear_cells:self.clear_cells + 1, -self.clear_cells:self.clear_cells + 1]
        occ = codes == 2
        for c in self.virtual:
            occ[c] = True
        blocked = ndimage.binary_dilation(occ, structure=(xx ** 2 + yy ** 2) <= self.clear_cells ** 2)
        free = (codes == 1) & ~blocked
        start = self._cell(pose[:2])
        h, w = codes.shape
        if not (0 <= start[0] < h and 0 <= start[1] < w):
            self.path = []
            return
        free[start] = True
        targets = self.frontiers(codes) & free
        dist = np.full(codes.shape, -1, np.int32)
        dist[start] = 0
        front = np.zeros(codes.shape, bool)
        front[start] = True
        reached = front.copy()
        d = 0
        goal = None
        while front.any():
            hit = front & targets
            if hit.any():
                goal = tuple(np.argwhere(hit)[0])
                break
            d += 1
            front = ndimage.binary_dilation(front, _N8) & free & ~reached
            reached |= front
            dist[front] = d
        if goal is None:
            self.path, self.goal = [], None
            return
        path, cur = [goal], goal
        while dist[cur] > 0:  # walk back down the wavefront
            i, j = cur
            nb = [(i + di, j + dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di or dj) and 0 <= i + di < h and 0 <= j + dj < w]
            cur = min((c for c in nb if dist[c] >= 0), key=lambda c: dist[c])
            path.append(cur)
        self.path = [self._xy(c) for c in path[::-1]]
        self.goal = goal

    def act(self, obs: dict) -> np.ndarray:
        codes, pose = obs["map"], np.asarray(obs["pose"], dtype=float)
        self.steps += 1
        if self.last_pose is not None and self.last_v > 0 and np.allclose(pose, self.last_pose, atol=1e-6):
            # bumped into something the map does not show: remember the spot ahead and replan
            ahead = pose[:2] + (self.clear_cells + 1) * self.res * np.array([np.cos(pose[2]), np.sin(pose[2])])
            self.virtual.add(self._cell(ahead))
            self.path = []
        self.last_pose = pose.copy()
        a = self._act(codes, pose)
        self.last_v = float(a[0])
        return a

    def _act(self, codes: np.ndarray, pose: np.ndarray) -> np.ndarray:
        stale = self.goal is None or codes[self.goal] != 1 or not self.frontiers(codes)[self.goal]
        if stale or self.steps % self.replan_every == 0 or not self.path:
            self.plan(codes, pose)
        if not self.path:
            return np.array([0.0, self.omega_max], np.float32)
        while len(self.path) > 1 and np.linalg.norm(self.path[0] - pose[:2]) < self.lookahead:
            self.path.pop(0)
        target = self.path[0]
        delta = target - pose[:2]
        err = float(np.arctan2(np.sin(np.arctan2(delta[1], delta[0]) - pose[2]), np.cos(np.arctan2(delta[1], delta[0]) - pose[2])))
        if abs(err) > 0.5:
            return np.array([0.0, np.clip(2.0 * err, -self.omega_max, self.omega_max)], np.float32)
        return np.array([self.v_max * max(0.2, 1 - abs(err)), np.clip(2.0 * err, -self.omega_max, self.omega_max)], np.float32)
