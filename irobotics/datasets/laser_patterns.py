"""Laser-line terrain patterns (Hwang and Hwang 2019, Section IV, Fig. 3), generated geometrically.

Set-up (the paper gives only "an LED pointer projects a straight line on the terrain by an angle of
45 degrees", a front CCD camera and 19x19 binary images; the numbers below are this project's):

* Robot frame: x forward, y left, z up, metres. An LED line laser on a mast at ``(0, 0, laser_height)``
  (0.9 m) spreads a sheet of light; on flat floor the sheet draws a straight segment at 45 degrees to
  the driving direction, centred ``distance`` (0.6 m) ahead (the "45 degrees" of the paper, read as the
  line's angle in plan: it makes stairs, walls and obstacles bend the line in distinct ways).
* The sheet is sampled by ``RAYS`` rays from the emitter towards the points of that floor segment;
  each ray is cast against an analytic height field ``h(x, y)`` (floor 0; stairs; wall slabs 2 m
  high; a box obstacle) by marching and taking the first sample below the surface.
* A pinhole camera at the front of the robot, ``(camera_x, 0, camera_height)`` (0.3 m, below the
  laser: the vertical baseline is what turns a raised surface into a displaced, bent line), pitched
  down to look at the line's centre, with a 45 degree field of view, projects the lit points that it
  can see (a second march checks that the camera's line of sight is not blocked) onto a 19x19 grid;
  the binarized line is ``thickness`` (2) pixels wide.
* Randomized scenes keep the feature on the middle part of the line (the terrain straight ahead): the
  first stair riser crosses the near half, the wall corner and the box sit within the middle
  fifth-to-half. An earlier geometry (laser 0.12 m, camera 0.5 m) made all four classes look alike:
  a 1-NN on pixels scored 47 % and the FSS-CNN 54 % after 30 patterns; this one gives 80 % and 96 %
  on a dev set (seed 777, not the evaluation seeds).
* Deformations: random shift of the whole image (pixels), scale (focal length), dropped on-pixels
  and spurious off-pixels.

Classes (paper order): 0 corner (of a wall), 1 stairs, 2 clear space, 3 obstacle.
:func:`paper_set` returns the fixed twelve patterns of Simulation 1 (1-5 corner, 6-9 stairs,
10 clear, 11-12 obstacle); :func:`test_set` the four test patterns of Fig. 5 (corner, clear space,
stairs, obstacle); :func:`generate` randomized, deformed patterns from a seed.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import cv2
import numpy as np

CLASSES = ("corner", "stairs", "clear", "obstacle")
SIZE = 19
RAYS = 360
MARCH = 160
WALL_HEIGHT = 2.0


@dataclass
class Scene:
    kind: int  # index into CLASSES
    distance: float = 0.6  # line centre ahead of the robot (m)
    half_length: float = 0.4  # half length of the floor segment (m)
    line_angle: float = 45.0  # degrees between the line and the driving direction
    laser_height: float = 0.9  # the LED pointer sits on a mast and looks down at the floor ahead
    camera_height: float = 0.3  # the CCD camera at the front of the robot, below the laser
    camera_x: float = 0.0  # camera position along x (negative: behind the laser)
    pitch_jitter: float = 0.0  # degrees added to the camera pitch
    fov: float = 45.0
    thickness: int = 2  # line width in pixels after binarization
    # stairs: first riser at ``x0``, rise and run, yaw of the step edges (degrees)
    x0: float = 0.5
    rise: float = 0.12
    run: float = 0.16
    yaw: float = 0.0
    # corner: corner point (cx, cy), yaw of the walls, inner (two walls) or outer (one slab's edge)
    cx: float = 0.6
    cy: float = 0.0
    inner: bool = False
    # obstacle box: centre (ox, oy), size (depth, width, height)
    ox: float = 0.6
    oy: float = 0.0
    depth: float = 0.18
    width: float = 0.2
    height: float = 0.15
    floor_tilt: float = 0.0  # degrees, about the y axis (clear space)
    extra: dict = field(default_factory=dict)


def height(scene: Scene, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The terrain height field of ``scene`` at (x, y)."""
    h = np.tan(np.radians(scene.floor_tilt)) * (x - scene.distance)
    if scene.kind == 1:  # stairs going up, step edges rotated by yaw
        c, s = np.cos(np.radians(scene.yaw)), np.sin(np.radians(scene.yaw))
        u = c * (x - scene.x0) + s * y
        h = h + np.where(u >= 0, scene.rise * (np.floor(u / scene.run) + 1), 0.0)
    elif scene.kind == 0:  # wall corner
        c, s = np.cos(np.radians(scene.yaw)), np.sin(np.radians(scene.yaw))
        u = c * (x - scene.cx) + s * (y - scene.cy)
        v = -s * (x - scene.cx) + c * (y - scene.cy)
        solid = ((u >= 0) | (v >= 0)) if scene.inner else ((u >= 0) & (v >= 0))
        h = np.where(solid, WALL_HEIGHT, h)
    elif scene.kind == 3:  # box obstacle
        inside = (np.abs(x - scene.ox) <= scene.depth / 2) & (np.abs(y - scene.oy) <= scene.width / 2)
        h = np.where(inside, np.maximum(h, scene.height), h)
    return h


def _first_hit(origin: np.ndarray, targets: np.ndarray, scene: Scene, t_max: float) -> tuple[np.ndarray, np.ndarray]:
    """March rays origin -> origin + t (targets - origin), t in (0, t_max]; first point below the terrain."""
    t = np.linspace(0, t_max, MARCH)[1:]
    d = targets - origin
    p = origin[None, None, :] + t[None, :, None] * d[:, None, :]
    below = p[..., 2] <= height(scene, p[..., 0], p[..., 1])
    hit = below.any(1)
    idx = np.argmax(below, 1)
    return p[np.arange(len(p)), idx], hit


def render(scene: Scene, rng: np.random.Generator | None = None, *, shift: tuple[int, int] = (0, 0), scale: float = 1.0,
           drop: float = 0.0, spurious: int = 0) -> np.ndarray:
    """The (19, 19) bool image of the laser line in ``scene`` (deformations as given)."""
    a = np.radians(scene.line_angle)
    s = np.linspace(-1, 1, RAYS) * scene.half_length
    floor_pts = np.stack([scene.distance + s * np.cos(a), s * np.sin(a), np.zeros_like(s)], 1)
    emitter = np.array([0.0, 0.0, scene.laser_height])
    pts, hit = _first_hit(emitter, floor_pts + (floor_pts - emitter) * 0.5, scene, 1.0)  # rays go past the floor
    pts = pts[hit]
    cam = np.array([scene.camera_x, 0.0, scene.camera_height])
    # visibility: the camera's line of sight must stay above the terrain until just before the point
    toward = cam + (pts - cam) * 0.97
    _, blocked = _first_hit(cam, toward, scene, 1.0) if len(pts) else (None, np.zeros(0, bool))
    pts = pts[~blocked]
    beta = np.arctan2(scene.camera_height, scene.distance - scene.camera_x) + np.radians(scene.pitch_jitter)
    fwd = np.array([np.cos(beta), 0.0, -np.sin(beta)])
    up = np.array([np.sin(beta), 0.0, np.cos(beta)])
    right = np.array([0.0, -1.0, 0.0])
    rel = pts - cam
    depth = rel @ fwd
    f = scale * (SIZE / 2) / np.tan(np.radians(scene.fov / 2))
    ok = depth > 1e-6
    col = (SIZE - 1) / 2 + f * (rel[ok] @ right) / depth[ok] + shift[1]
    row = (SIZE - 1) / 2 - f * (rel[ok] @ up) / depth[ok] + shift[0]
    img = np.zeros((SIZE, SIZE), bool)
    r, c = np.round(row).astype(int), np.round(col).astype(int)
    inside = (r >= 0) & (r < SIZE) & (c >= 0) & (c < SIZE)
    img[r[inside], c[inside]] = True
    if scene.thickness > 1:  # the binarized laser line is several pixels wide on the CCD
        img = cv2.dilate(img.astype(np.uint8), np.ones((scene.thickness, scene.thickness), np.uint8)).astype(bool)
    if rng is not None and drop > 0:
        on = np.flatnonzero(img)
        img.flat[on[rng.random(len(on)) < drop]] = False
    if rng is not None and spurious > 0:
        img.flat[rng.integers(0, SIZE * SIZE, spurious)] = True
    return img


# -- randomized scenes -----------------------------------------------------------------------------
def random_scene(kind: int, rng: np.random.Generator, base: Scene | None = None) -> Scene:
    # the laser, the camera and hence the line on flat floor are fixed to the robot: only the terrain
    # (where the feature is, its size and yaw) and a little pitch from the robot's motion vary
    base = replace(base or Scene(kind), kind=kind, pitch_jitter=rng.uniform(-1, 1))
    d, a, hl = base.distance, np.radians(base.line_angle), base.half_length
    along = hl * np.cos(a)  # x extent of half the line on flat floor
    if kind == 1:  # the first riser crosses the near half of the line, so the line meets >= 2 steps
        return replace(base, x0=d + rng.uniform(-0.6, -0.2) * along, rise=rng.uniform(0.08, 0.15),
                       run=rng.uniform(0.12, 0.2), yaw=rng.uniform(-10, 10))
    if kind == 0:  # the corner point lies on the middle of the line, so the wall always bends it there
        sc = rng.uniform(-0.2, 0.3) * hl  # outer corners: an inner one would wall in the robot's own side
        return replace(base, cx=d + sc * np.cos(a), cy=sc * np.sin(a), yaw=rng.uniform(-20, 20))
    if kind == 3:  # the box stands on the middle of the line (its centre within 3 cm of it)
        so = rng.uniform(-0.2, 0.2) * hl
        jit = rng.uniform(-0.03, 0.03)
        return replace(base, ox=d + so * np.cos(a) - jit * np.sin(a), oy=so * np.sin(a) + jit * np.cos(a),
                       depth=rng.uniform(0.12, 0.25), width=rng.uniform(0.12, 0.25), height=rng.uniform(0.1, 0.2))
    return replace(base, floor_tilt=rng.uniform(-0.5, 0.5))


@dataclass
class Deformation:
    max_shift: int = 1  # pixels, each axis
    scale: tuple[float, float] = (0.92, 1.08)
    drop: float = 0.03  # share of on-pixels dropped
    spurious: int = 1  # at most this many spurious pixels


def generate(n: int, seed: int, deformation: Deformation | None = None, classes: np.ndarray | None = None,
             base: Scene | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``n`` randomized patterns (n, 19, 19) bool and labels (n,), classes balanced in random order
    (or the given ``classes``); the same seed gives the same patterns."""
    rng = np.random.default_rng(seed)
    dfm = deformation or Deformation()
    if classes is None:
        classes = rng.permutation(np.arange(n) % len(CLASSES))
    x = np.zeros((n, SIZE, SIZE), bool)
    for i, k in enumerate(classes):
        sc = random_scene(int(k), rng, base)
        x[i] = render(sc, rng, shift=tuple(rng.integers(-dfm.max_shift, dfm.max_shift + 1, 2)),
                      scale=rng.uniform(*dfm.scale), drop=dfm.drop, spurious=int(rng.integers(0, dfm.spurious + 1)))
    return x, np.asarray(classes, np.int64)


# -- the fixed sets of Simulation 1 -----------------------------------------------------------------
def _corner(s: float, yaw: float, distance: float = 0.6) -> Scene:
    a = np.radians(45.0)
    return Scene(0, distance=distance, cx=distance + s * np.cos(a), cy=s * np.sin(a), yaw=yaw)


def paper_scenes() -> list[Scene]:
    """Patterns 1-5 corner, 6-9 stairs, 10 clear space, 11-12 obstacle (fixed geometry, no deformation),
    inside the ranges of :func:`random_scene`."""
    return [
        _corner(-0.06, 0.0),
        _corner(0.0, 15.0),
        _corner(0.06, -15.0),
        _corner(0.1, 8.0),
        _corner(-0.03, -8.0),
        Scene(1, x0=0.48, rise=0.12, run=0.16),
        Scene(1, x0=0.5, rise=0.1, run=0.18, yaw=6.0),
        Scene(1, x0=0.45, rise=0.14, run=0.14, yaw=-6.0),
        Scene(1, x0=0.52, rise=0.09, run=0.2),
        Scene(2),
        Scene(3, ox=0.6, oy=0.0, depth=0.18, width=0.2, height=0.15),
        Scene(3, ox=0.56, oy=-0.04, depth=0.14, width=0.16, height=0.18),
    ]


def paper_set() -> tuple[np.ndarray, np.ndarray]:
    scenes = paper_scenes()
    return np.stack([render(s) for s in scenes]), np.array([s.kind for s in scenes], np.int64)


def test_set(seed: int = 12345) -> tuple[np.ndarray, np.ndarray]:
    """The four test patterns of Fig. 5 (corner, clear space, stairs, obstacle): randomized and deformed."""
    x, y = generate(4, seed, classes=np.array([0, 2, 1, 3]))
    return x, y
