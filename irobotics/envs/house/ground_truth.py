"""Ground-truth 2-D occupancy of a house at a given resolution, from its geometry.

A cell is occupied when a part that reaches into the robot's height band [z_min, z_max] overlaps the
cell's square (boxes: any overlap of the rectangles; cylinders: the cell's square within the radius). This
is what a 2-D map of that band should mark. For the map metrics (:mod:`irobotics.mapping.metrics`) the
interior free space is the free area connected to the tour's start, and the *surface* cells are the
occupied cells next to it (a sensor can only see those; the inside of a wall or a cabinet is unobservable).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from irobotics.envs.house.layout import OBSTACLE_CATEGORIES, House


@dataclass
class GroundTruthGrid:
    occupied: np.ndarray  # (H, W) bool, row 0 at y = origin[1]
    obstacle: np.ndarray  # (H, W) bool: occupied by a table, chair or low obstacle
    interior: np.ndarray  # (H, W) bool: free cells connected to the start
    surface: np.ndarray  # (H, W) bool: occupied cells 8-adjacent to interior free cells
    resolution: float
    origin: tuple[float, float]


def grid_shape(house: House, resolution: float, margin: float) -> tuple[int, int]:
    return int(np.ceil((house.width + 2 * margin) / resolution)), int(np.ceil((house.length + 2 * margin) / resolution))


def rasterize(parts, shape, resolution: float, origin, z_min: float, z_max: float) -> np.ndarray:
    occ = np.zeros(shape, dtype=bool)
    ox, oy = origin
    for p in parts:
        if p.zmax < z_min or p.zmin > z_max:
            continue
        cx, cy = p.center[0], p.center[1]
        hx, hy = p.half[0], p.half[1]
        i0, i1 = int(np.floor((cy - hy - oy) / resolution)), int(np.floor((cy + hy - oy) / resolution - 1e-9))
        j0, j1 = int(np.floor((cx - hx - ox) / resolution)), int(np.floor((cx + hx - ox) / resolution - 1e-9))
        i0, j0 = max(i0, 0), max(j0, 0)
        i1, j1 = min(i1, shape[0] - 1), min(j1, shape[1] - 1)
        if i1 < i0 or j1 < j0:
            continue
        if p.kind == "box":
            occ[i0:i1 + 1, j0:j1 + 1] = True
        else:  # cylinder: the square of the cell overlaps the disc
            ii, jj = np.mgrid[i0:i1 + 1, j0:j1 + 1]
            x0, y0 = ox + jj * resolution, oy + ii * resolution
            dx = np.maximum(np.maximum(x0 - cx, cx - (x0 + resolution)), 0.0)
            dy = np.maximum(np.maximum(y0 - cy, cy - (y0 + resolution)), 0.0)
            occ[i0:i1 + 1, j0:j1 + 1] |= dx ** 2 + dy ** 2 < hx ** 2
    return occ


def ground_truth_grid(house: House, resolution: float = 0.05, z_min: float = 0.05, z_max: float = 0.8,
                      margin: float = 0.5, start_xy=None) -> GroundTruthGrid:
    shape = grid_shape(house, resolution, margin)
    origin = (-margin, -margin)
    occ = rasterize(house.parts, shape, resolution, origin, z_min, z_max)
    obst = rasterize([p for p in house.parts if p.category in OBSTACLE_CATEGORIES], shape, resolution, origin, z_min, z_max)
    start = house.room((0, 0)).center if start_xy is None else np.asarray(start_xy)
    labels, _ = ndimage.label(~occ)
    si, sj = int((start[1] - origin[1]) / resolution), int((start[0] - origin[0]) / resolution)
    interior = labels == labels[si, sj]
    surface = occ & ndimage.binary_dilation(interior, structure=np.ones((3, 3), bool))
    return GroundTruthGrid(occ, obst, interior, surface, resolution, origin)


def visible_surface(gt: GroundTruthGrid, poses_xyyaw: np.ndarray, fov: float, range_max: float, rays: int = 160,
                    every: int = 5) -> np.ndarray:
    """Surface cells that a sensor with horizontal field of view ``fov`` (rad) and ``range_max`` sees from the
    ground-truth poses (every ``every``-th): the first occupied cell along each of ``rays`` 2-D rays, traced
    every half cell. The map metrics score recall on these (a map cannot mark what the tour never faced)."""
    occ = gt.occupied
    h, w = occ.shape
    res = gt.resolution
    steps = np.arange(1, int(range_max / (res / 2)) + 1) * (res / 2)
    seen = np.zeros_like(occ)
    rel = np.linspace(-fov / 2, fov / 2, rays)
    for x, y, yaw in np.asarray(poses_xyyaw)[::every]:
        ang = yaw + rel
        px = x + np.cos(ang)[:, None] * steps
        py = y + np.sin(ang)[:, None] * steps
        j = np.clip(((px - gt.origin[0]) / res).astype(np.int64), 0, w - 1)
        i = np.clip(((py - gt.origin[1]) / res).astype(np.int64), 0, h - 1)
        blocked = occ[i, j]
        first = np.argmax(blocked, axis=1)
        has = blocked[np.arange(rays), first]
        seen[i[has, first[has]], j[has, first[has]]] = True
    return seen & gt.surface
