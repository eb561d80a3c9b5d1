"""Log-odds occupancy grid (Alban et al., Section III-C: Table I, eqs. 8-11; Thrun, Burgard, Fox 2006, Table 9.1).

Each cell m_i keeps l_{t,i} = log p / (1 - p) (eq. 8). A scan updates, for every cell in its perceptual
range (the cells its beams cross or end in), l_{t,i} = l_{t-1,i} + ism(m_i, x_t, z_t) - l_0 (Table I line 3;
the text prints it garbled, this is the binary Bayes filter it cites) and leaves the others as they are
(line 5). The inverse sensor model (eq. 10) is log(p_occ / (1 - p_occ)) in the cell where a beam ends on an
obstacle and log(p_free / (1 - p_free)) in the cells it crosses; l_0 is the prior of eq. (11). Log-odds are
clamped to [l_min, l_max] so that the map stays responsive. Probabilities come back by eq. (9),
p = 1 - 1 / (1 + exp l).

Beams are traced by sampling every half cell from the sensor to the end point (each cell counted once per
scan; a cell that is an end point of one beam and crossed by another counts as occupied, as in ROS's
costmaps and gmapping). Row ``i`` of the arrays is y = origin_y + (i + 0.5) resolution.
"""

from __future__ import annotations

import numpy as np

from irobotics.errors import ConfigError
from irobotics.mapping.config import GridConfig


def logit(p: float) -> float:
    return float(np.log(p / (1.0 - p)))


class OccupancyGrid:
    def __init__(self, shape: tuple[int, int], origin: tuple[float, float], cfg: GridConfig = GridConfig()):
        if len(shape) != 2 or min(shape) < 1:
            raise ConfigError(f"grid shape: expected two positive sizes, got {shape}")
        self.cfg = cfg
        self.resolution = cfg.resolution
        self.origin = (float(origin[0]), float(origin[1]))
        self.l0 = logit(cfg.p_prior)  # eq. (11)
        self.l_occ = logit(cfg.p_occ)  # eq. (10) at the hit
        self.l_free = logit(cfg.p_free)  # eq. (10) along the beam
        self.log_odds = np.full(shape, self.l0, dtype=np.float32)
        self.observed = np.zeros(shape, dtype=bool)

    @property
    def shape(self) -> tuple[int, int]:
        return self.log_odds.shape

    def cell(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) indices of world points (N, 2) (may fall outside the grid)."""
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        return (np.floor((xy[:, 1] - self.origin[1]) / self.resolution).astype(np.int64),
                np.floor((xy[:, 0] - self.origin[0]) / self.resolution).astype(np.int64))

    def _inside(self, i, j):
        return (i >= 0) & (i < self.shape[0]) & (j >= 0) & (j < self.shape[1])

    def beam_cells(self, sensor_xy, ends_xy, hit) -> tuple[np.ndarray, np.ndarray]:
        """Flat indices of the cells crossed (free) and ended on (occupied) by the beams of one scan."""
        s = np.asarray(sensor_xy, dtype=np.float64).reshape(2)
        e = np.asarray(ends_xy, dtype=np.float64).reshape(-1, 2)
        hit = np.asarray(hit, dtype=bool).reshape(-1)
        if not (np.isfinite(s).all() and np.isfinite(e).all()):
            raise ValueError("scan: sensor position and beam end points must be finite")
        step = self.resolution / 2
        length = np.linalg.norm(e - s, axis=1)
        n = np.maximum(np.ceil(length / step).astype(np.int64), 1)
        beam = np.repeat(np.arange(len(e)), n)
        start = np.cumsum(n) - n
        k = np.arange(n.sum()) - np.repeat(start, n)
        frac = (k / np.repeat(n, n))[:, None]
        pts = s + frac * (e[beam] - s)  # from the sensor up to (excluding) the end point
        i, j = self.cell(pts)
        ok = self._inside(i, j)
        free = np.unique(i[ok] * self.shape[1] + j[ok])
        hi, hj = self.cell(e[hit])
        okh = self._inside(hi, hj)
        occ = np.unique(hi[okh] * self.shape[1] + hj[okh])
        if not hit.all():  # beams without a hit also clear the cell they end in
            mi, mj = self.cell(e[~hit])
            okm = self._inside(mi, mj)
            free = np.union1d(free, mi[okm] * self.shape[1] + mj[okm])
        return np.setdiff1d(free, occ, assume_unique=True), occ

    def update(self, sensor_xy, ends_xy, hit) -> None:
        """Table I for one scan: beams from ``sensor_xy`` to ``ends_xy`` (N, 2); ``hit`` (N,) marks beams that end on
        an obstacle (the others end at free space: range limit or floor)."""
        if len(np.asarray(ends_xy).reshape(-1, 2)) == 0:
            return
        free, occ = self.beam_cells(sensor_xy, ends_xy, hit)
        L = self.log_odds.reshape(-1)
        L[free] += self.l_free - self.l0
        L[occ] += self.l_occ - self.l0
        np.clip(L, self.cfg.l_min, self.cfg.l_max, out=L)
        obs = self.observed.reshape(-1)
        obs[free] = True
        obs[occ] = True

    def probability(self) -> np.ndarray:
        """Eq. (9)."""
        return 1.0 - 1.0 / (1.0 + np.exp(self.log_odds.astype(np.float64)))

    def occupancy(self) -> np.ndarray:
        """ROS OccupancyGrid values (int8): 100 occupied, 0 free, -1 unknown (map_server's trinary thresholds)."""
        p = self.probability()
        out = np.full(self.shape, -1, dtype=np.int8)
        out[(p <= self.cfg.free_thresh) & self.observed] = 0
        out[(p >= self.cfg.occupied_thresh) & self.observed] = 100
        return out


class MapCreator:
    """The 2-D OGM creator (Table VI): a scan is integrated only after the base moved ``linear_update`` m or turned
    ``angular_update`` rad since the last integrated scan (or ``temporal_update`` s passed, when > 0)."""

    def __init__(self, grid: OccupancyGrid):
        self.grid = grid
        self.last: tuple[float, np.ndarray] | None = None
        self.integrated = 0

    def due(self, stamp: float, pose_xyyaw: np.ndarray) -> bool:
        if self.last is None:
            return True
        t0, p0 = self.last
        c = self.grid.cfg
        d = float(np.hypot(*(pose_xyyaw[:2] - p0[:2])))
        a = abs(float(np.arctan2(np.sin(pose_xyyaw[2] - p0[2]), np.cos(pose_xyyaw[2] - p0[2]))))
        return d >= c.linear_update or a >= c.angular_update or (c.temporal_update > 0 and stamp - t0 >= c.temporal_update)

    def add(self, stamp: float, pose_xyyaw: np.ndarray, sensor_xy, ends_xy, hit) -> bool:
        if not self.due(stamp, pose_xyyaw):
            return False
        self.grid.update(sensor_xy, ends_xy, hit)
        self.last = (stamp, np.asarray(pose_xyyaw, dtype=float).copy())
        self.integrated += 1
        return True
