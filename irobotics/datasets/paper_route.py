"""The route of Cai, Kao, Lin (iRobotics 2(3), 2019): landmarks A-H of Table II and the loop through them.

``LANDMARKS`` holds Table II as printed: WGS84 longitude, latitude (the "Ground Truth" column) and the TWD97 /
TM2 X-Y the paper gives for each (row H is printed "120.481073.23.558502" and "197024.5.2606225.79": read
120.481073, 23.558502 and 197024.5, 2606225.79). :func:`route_polyline` is the closed loop A -> B -> ... -> H ->
A in local metres about landmark A (about 250 m); :func:`resample_route` places points along it at a fixed
arc-length spacing with the corners rounded to a given turn radius (a wheeled robot does not turn on the spot
at speed).
"""

from __future__ import annotations

import numpy as np

from irobotics.errors import ConfigError

# landmark: (longitude, latitude, X, Y) as printed in Table II
LANDMARKS: dict[str, tuple[float, float, float, float]] = {
    "A": (120.481276, 23.55854, 197045.24, 2606229.92),
    "B": (120.481362, 23.558432, 197053.97, 2606217.92),
    "C": (120.481258, 23.558173, 197043.25, 2606189.28),
    "D": (120.481144, 23.55791, 197031.51, 2606160.2),
    "E": (120.480932, 23.557887, 197009.86, 2606157.73),
    "F": (120.480851, 23.558014, 197001.64, 2606171.83),
    "G": (120.480938, 23.558243, 197010.61, 2606197.15),
    "H": (120.481073, 23.558502, 197024.5, 2606225.79),
}
ORDER = "ABCDEFGH"


def landmark_lonlat() -> np.ndarray:
    """(8, 2) longitude, latitude of A..H."""
    return np.array([LANDMARKS[k][:2] for k in ORDER])


def landmark_xy_printed() -> np.ndarray:
    """(8, 2) the X-Y of Table II as printed."""
    return np.array([LANDMARKS[k][2:] for k in ORDER])


def route_polyline(origin_xy=None) -> np.ndarray:
    """The closed loop A..H, A as (9, 2) local metres about ``origin_xy`` (default: landmark A's printed X-Y)."""
    xy = landmark_xy_printed()
    origin = xy[0] if origin_xy is None else np.asarray(origin_xy, dtype=float)
    return np.vstack([xy, xy[:1]]) - origin


def resample_route(poly: np.ndarray, spacing: float, turn_radius: float = 2.0) -> np.ndarray:
    """Points along the polyline ``poly`` (K, 2) every ``spacing`` metres, corners replaced by circular arcs of
    ``turn_radius`` (shrunk where a segment is too short). Returns (N, 2)."""
    if spacing <= 0:
        raise ConfigError(f"route spacing: must be > 0, got {spacing}")
    pts = [poly[0]]
    dense = []
    for k in range(1, len(poly) - 1):
        a, b, c = poly[k - 1], poly[k], poly[k + 1]
        u, w = (b - a) / np.linalg.norm(b - a), (c - b) / np.linalg.norm(c - b)
        turn = np.arctan2(u[0] * w[1] - u[1] * w[0], u @ w)
        if abs(turn) < 1e-6:
            pts.append(b)
            continue
        r = min(turn_radius, 0.45 * min(np.linalg.norm(b - a), np.linalg.norm(c - b)) / max(np.tan(abs(turn) / 2), 1e-9))
        d = r * np.tan(abs(turn) / 2)
        p0 = b - u * d
        normal = np.array([-u[1], u[0]]) * np.sign(turn)
        centre = p0 + normal * r
        ang0 = np.arctan2(*(p0 - centre)[::-1])
        for s in np.linspace(0, 1, 24):
            ang = ang0 + s * turn
            pts.append(centre + r * np.array([np.cos(ang), np.sin(ang)]))
    pts.append(poly[-1])
    dense = np.array(pts)
    seg = np.linalg.norm(np.diff(dense, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    q = np.arange(0.0, s[-1], spacing)
    return np.stack([np.interp(q, s, dense[:, 0]), np.interp(q, s, dense[:, 1])], axis=1)
