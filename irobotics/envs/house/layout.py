"""Procedural one-floor house from a seed (the virtual environment of Alban et al., Section V-B: one floor,
six rooms, about 15 m x 10 m, tables, cabinets, chairs and bins).

The footprint ``length x width`` is split into a 3 x 2 grid of rooms at jittered positions; every wall has
a thickness of ``wall_thickness`` and a height of ``wall_height``. Doors (``door_width`` gaps) join the
rooms along the cycle (0,0) -> (1,0) -> (2,0) -> (2,1) -> (1,1) -> (0,1) -> (0,0) that the scripted tour
follows, and with probability 1/2 the two middle rooms. Furniture goes along the walls, outside the keep-out
areas of the tour (the room centre, where the robot turns on the spot, and the corridors from each door to
the centre): per room one table (a top at 0.72-0.78 m on four legs) with up to two chairs, one or two
cabinets, a bin and one or two low boxes (8-15 cm, under the camera's row). Every part is an axis-aligned
box or an upright cylinder (:class:`Part`), so the ground-truth occupancy is exact (:mod:`.ground_truth`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from irobotics.errors import ConfigError

OBSTACLE_CATEGORIES = ("table", "chair", "low")  # what obstacle_recall scores: tables, chairs and low obstacles


@dataclass(frozen=True)
class Part:
    """An axis-aligned box (``half`` = half sizes) or an upright cylinder (``half`` = (r, r, h/2))."""

    kind: str  # box | cylinder
    center: tuple[float, float, float]
    half: tuple[float, float, float]
    category: str  # wall | table | chair | cabinet | bin | low
    material: int = 0  # index into the house's texture set

    @property
    def zmin(self) -> float:
        return self.center[2] - self.half[2]

    @property
    def zmax(self) -> float:
        return self.center[2] + self.half[2]


@dataclass
class Room:
    index: tuple[int, int]
    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def center(self) -> np.ndarray:
        return np.array([(self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2])


@dataclass
class Door:
    rooms: tuple[tuple[int, int], tuple[int, int]]
    center: np.ndarray  # (x, y) on the wall's centre line
    normal: np.ndarray  # unit vector from rooms[0] to rooms[1]


@dataclass
class House:
    seed: int
    length: float
    width: float
    rooms: dict = field(default_factory=dict)  # (i, j) -> Room
    doors: list = field(default_factory=list)
    parts: list = field(default_factory=list)
    wall_height: float = 2.5

    def room(self, ij) -> Room:
        return self.rooms[tuple(ij)]

    def door_between(self, a, b) -> Door:
        for d in self.doors:
            if set(d.rooms) == {tuple(a), tuple(b)}:
                return d if d.rooms[0] == tuple(a) else Door((tuple(a), tuple(b)), d.center, -d.normal)
        raise KeyError(f"no door between rooms {a} and {b}")


TOUR_CYCLE = ((0, 0), (1, 0), (2, 0), (2, 1), (1, 1), (0, 1), (0, 0))


def _wall_boxes(x0, y0, x1, y1, gaps, t, h, material):
    """Boxes of a straight wall from (x0, y0) to (x1, y1) (axis-aligned), leaving the (centre, width) gaps."""
    horizontal = abs(y1 - y0) < 1e-9
    a, b = (x0, x1) if horizontal else (y0, y1)
    cuts = sorted((c - w / 2, c + w / 2) for c, w in gaps)
    segs, s = [], a
    for g0, g1 in cuts:
        segs.append((s, g0))
        s = g1
    segs.append((s, b))
    out = []
    for s0, s1 in segs:
        if s1 - s0 < 1e-6:
            continue
        if horizontal:
            out.append(Part("box", ((s0 + s1) / 2, y0, h / 2), ((s1 - s0) / 2, t / 2, h / 2), "wall", material))
        else:
            out.append(Part("box", (x0, (s0 + s1) / 2, h / 2), (t / 2, (s1 - s0) / 2, h / 2), "wall", material))
    return out


def _rect_dist(p: np.ndarray, c: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance of points p (N, 2) to the axis-aligned rectangle (centre c, half sizes)."""
    d = np.maximum(np.abs(p - c) - half, 0.0)
    return np.hypot(d[:, 0], d[:, 1])


def generate_house(seed: int, length: float = 15.0, width: float = 10.0, wall_thickness: float = 0.1,
                   wall_height: float = 2.5, door_width: float = 0.9, n_materials: int = 8,
                   furniture: bool = True) -> House:
    """The house of ``seed`` (deterministic)."""
    if length < 11.0 or width < 7.5:
        raise ConfigError(f"env.house_length/house_width: a 3 x 2 house needs at least 11 m x 7.5 m, got {length} x {width}")
    rng = np.random.default_rng(seed)
    t, h = wall_thickness, wall_height
    xs = [0.0, length / 3 + rng.uniform(-0.6, 0.6), 2 * length / 3 + rng.uniform(-0.6, 0.6), length]
    ys = [0.0, width / 2 + rng.uniform(-0.7, 0.7), width]
    house = House(seed, length, width, wall_height=h)
    for i in range(3):
        for j in range(2):
            house.rooms[(i, j)] = Room((i, j), xs[i] + t / 2, ys[j] + t / 2, xs[i + 1] - t / 2, ys[j + 1] - t / 2)
    pairs = [(TOUR_CYCLE[k], TOUR_CYCLE[k + 1]) for k in range(len(TOUR_CYCLE) - 1)]
    if rng.random() < 0.5:
        pairs.append(((1, 0), (1, 1)))
    margin = 0.35 + door_width / 2
    for a, b in pairs:
        ra = house.room(a)
        if a[1] == b[1]:  # east-west neighbours: the wall x = xs[max(i)]
            xw = xs[max(a[0], b[0])]
            y = rng.uniform(ra.y0 + margin + 0.6, ra.y1 - margin - 0.6)
            normal = np.array([1.0, 0.0]) if b[0] > a[0] else np.array([-1.0, 0.0])
            house.doors.append(Door((a, b), np.array([xw, y]), normal))
        else:
            yw = ys[1]
            x = rng.uniform(ra.x0 + margin + 0.6, ra.x1 - margin - 0.6)
            normal = np.array([0.0, 1.0]) if b[1] > a[1] else np.array([0.0, -1.0])
            house.doors.append(Door((a, b), np.array([x, yw]), normal))
    mat = lambda: int(rng.integers(0, n_materials))  # noqa: E731 - one draw per wall
    # outer walls (full length, corners overlap), then the interior walls with their door gaps
    for (x0, y0, x1, y1) in [(0, 0, length, 0), (0, width, length, width), (0, 0, 0, width), (length, 0, length, width)]:
        ext = t / 2
        if y0 == y1:
            house.parts += _wall_boxes(x0 - ext, y0, x1 + ext, y1, [], t, h, mat())
        else:
            house.parts += _wall_boxes(x0, y0, x1, y1, [], t, h, mat())
    for k in (1, 2):
        gaps = [(d.center[1], door_width) for d in house.doors if abs(d.center[0] - xs[k]) < 1e-9 and d.normal[0] != 0]
        house.parts += _wall_boxes(xs[k], 0.0, xs[k], width, gaps, t, h, mat())
    gaps = [(d.center[0], door_width) for d in house.doors if d.normal[1] != 0]
    house.parts += _wall_boxes(0.0, ys[1], length, ys[1], gaps, t, h, mat())
    if furniture:
        for room in house.rooms.values():
            house.parts += _furnish(room, house, rng, n_materials)
    return house


def _keepout(room: Room, house: House) -> np.ndarray:
    """Sample points of the areas the tour needs clear: the centre disc and door-to-centre corridors."""
    c = room.center
    pts = [c + r * np.array([np.cos(a), np.sin(a)]) for r in (0.0, 0.5, 1.0) for a in np.linspace(0, 2 * np.pi, 16, endpoint=False)]
    for d in house.doors:
        if room.index not in d.rooms:
            continue
        sign = 1.0 if d.rooms[1] == room.index else -1.0  # the normal points into rooms[1]
        inside = d.center + sign * d.normal * 0.8
        for s in np.linspace(0, 1, 25):
            pts.append(d.center + s * (inside - d.center))
            pts.append(inside + s * (c - inside))
        pts += [d.center + sign * d.normal * 0.3 + np.array([-d.normal[1], d.normal[0]]) * k for k in (-0.7, 0.7)]
    return np.array(pts)


def _furnish(room: Room, house: House, rng: np.random.Generator, n_materials: int) -> list[Part]:
    keep = _keepout(room, house)
    placed: list[tuple[np.ndarray, np.ndarray]] = []  # footprints (centre, half) incl. clearance
    parts: list[Part] = []

    def try_place(half_xy, against_wall: bool, clearance: float, tries: int = 60):
        for _ in range(tries):
            hx, hy = half_xy if rng.random() < 0.5 else half_xy[::-1]
            if against_wall:
                side = int(rng.integers(4))
                if side in (0, 1):
                    x = rng.uniform(room.x0 + hx + 0.02, room.x1 - hx - 0.02)
                    y = room.y0 + hy + 0.02 if side == 0 else room.y1 - hy - 0.02
                else:
                    y = rng.uniform(room.y0 + hy + 0.02, room.y1 - hy - 0.02)
                    x = room.x0 + hx + 0.02 if side == 2 else room.x1 - hx - 0.02
            else:
                x = rng.uniform(room.x0 + hx + 0.3, room.x1 - hx - 0.3)
                y = rng.uniform(room.y0 + hy + 0.3, room.y1 - hy - 0.3)
            c, hh = np.array([x, y]), np.array([hx, hy])
            if (room.x1 - room.x0) < 2 * hx + 0.1 or (room.y1 - room.y0) < 2 * hy + 0.1:
                return None
            if _rect_dist(keep, c, hh).min() < 0.25 + clearance:
                continue
            if any(np.all(np.abs(c - pc) < hh + ph + clearance) for pc, ph in placed):
                continue
            placed.append((c, hh))
            return c, hh
        return None

    # table with up to two chairs beside it
    top_z = rng.uniform(0.72, 0.78)
    table_half = np.array([rng.uniform(0.4, 0.7), rng.uniform(0.3, 0.45)])
    spot = try_place(table_half, against_wall=False, clearance=0.3) or try_place(table_half, against_wall=True, clearance=0.1)
    if spot is not None:
        (x, y), (hx, hy) = spot
        m = int(rng.integers(n_materials))
        parts.append(Part("box", (x, y, top_z - 0.02), (hx, hy, 0.02), "table", m))
        for sx in (-1, 1):
            for sy in (-1, 1):
                parts.append(Part("box", (x + sx * (hx - 0.04), y + sy * (hy - 0.04), (top_z - 0.04) / 2), (0.02, 0.02, (top_z - 0.04) / 2), "table", m))
        for _ in range(int(rng.integers(1, 3))):
            chair = try_place(np.array([0.22, 0.22]), against_wall=False, clearance=0.15)
            if chair is None:
                continue
            (cx, cy), _ = chair
            cm = int(rng.integers(n_materials))
            parts.append(Part("box", (cx, cy, 0.45), (0.22, 0.22, 0.02), "chair", cm))
            for sx in (-1, 1):
                for sy in (-1, 1):
                    parts.append(Part("box", (cx + sx * 0.19, cy + sy * 0.19, 0.215), (0.015, 0.015, 0.215), "chair", cm))
            parts.append(Part("box", (cx + 0.2, cy, 0.7), (0.02, 0.22, 0.23), "chair", cm))
    for _ in range(int(rng.integers(1, 3))):  # cabinets against a wall
        spot = try_place(np.array([rng.uniform(0.4, 0.6), rng.uniform(0.2, 0.3)]), against_wall=True, clearance=0.1)
        if spot is not None:
            (x, y), (hx, hy) = spot
            hz = rng.uniform(0.4, 1.0)
            parts.append(Part("box", (x, y, hz), (hx, hy, hz), "cabinet", int(rng.integers(n_materials))))
    spot = try_place(np.array([0.16, 0.16]), against_wall=True, clearance=0.1)  # a bin
    if spot is not None:
        (x, y), _ = spot
        hz = rng.uniform(0.15, 0.22)
        parts.append(Part("cylinder", (x, y, hz), (0.15, 0.15, hz), "bin", int(rng.integers(n_materials))))
    for _ in range(int(rng.integers(1, 3))):  # low boxes under the camera's row
        spot = try_place(np.array([rng.uniform(0.12, 0.25), rng.uniform(0.12, 0.25)]), against_wall=False, clearance=0.15)
        if spot is not None:
            (x, y), (hx, hy) = spot
            hz = rng.uniform(0.04, 0.075)
            parts.append(Part("box", (x, y, hz), (hx, hy, hz), "low", int(rng.integers(n_materials))))
    return parts
