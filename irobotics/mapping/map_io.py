"""Map-Server output (Alban et al., Section IV-F, Fig. 4): ROS map_server's PGM + YAML, and a PNG.

map_saver writes an OccupancyGrid (100 occupied, 0 free, -1 unknown) as a binary PGM (P5, 8 bit) with
occupied = 0 (black), free = 254 (white), unknown = 205 (grey), the first image row being the top of the map
(largest y), and a YAML with ``image``, ``resolution``, ``origin: [x, y, yaw]`` (the lower-left cell's corner),
``negate: 0``, ``occupied_thresh: 0.65``, ``free_thresh: 0.196`` (``mode: trinary``). :func:`load_map` reads it
back as map_server does (p = (255 - value) / 255, occupied above occupied_thresh, free below free_thresh).
Files are written to temporary names and renamed (nothing half written); a file that is not a binary PGM
or a YAML without the keys is refused with the file named.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from irobotics.errors import DataError

OCC, FREE, UNKNOWN = 0, 254, 205


@dataclass
class MapFile:
    data: np.ndarray  # (H, W) int8: 100, 0, -1; row 0 at the origin's y (bottom)
    resolution: float
    origin: tuple[float, float, float]


def _atomic(path: Path, payload: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:6]}.tmp")
    tmp.write_bytes(payload)
    tmp.replace(path)


def to_pgm_pixels(data: np.ndarray) -> np.ndarray:
    px = np.full(data.shape, UNKNOWN, dtype=np.uint8)
    px[data == 0] = FREE
    px[data == 100] = OCC
    return px[::-1]  # top row = largest y


def save_map(stem, data: np.ndarray, resolution: float, origin=(0.0, 0.0, 0.0), png: bool = True) -> tuple[Path, Path]:
    """``stem.pgm`` + ``stem.yaml`` (+ ``stem.png``) of an OccupancyGrid array (values 100, 0, -1)."""
    stem = Path(stem)
    data = np.asarray(data)
    bad = ~np.isin(data, (-1, 0, 100))
    if data.ndim != 2 or bad.any():
        raise DataError(f"{stem.name}: a map holds 100, 0 or -1 in a 2-D array")
    px = to_pgm_pixels(data)
    h, w = px.shape
    pgm, yml = stem.with_suffix(".pgm"), stem.with_suffix(".yaml")
    _atomic(pgm, f"P5\n# CREATOR: irobotics map_io {resolution:.3f} m/pix\n{w} {h}\n255\n".encode() + px.tobytes())
    meta = {"image": pgm.name, "resolution": float(resolution), "origin": [float(origin[0]), float(origin[1]), float(origin[2])],
            "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196, "mode": "trinary"}
    _atomic(yml, yaml.safe_dump(meta, sort_keys=False).encode())
    if png:
        import cv2

        ok, buf = cv2.imencode(".png", px)
        _atomic(stem.with_suffix(".png"), buf.tobytes())
    return pgm, yml


def _read_pgm(path: Path) -> np.ndarray:
    raw = path.read_bytes()
    if not raw.startswith(b"P5"):
        raise DataError(f"{path}: not a binary PGM (P5) file")
    tokens, pos = [], 2
    while len(tokens) < 3:
        while pos < len(raw) and raw[pos:pos + 1].isspace():
            pos += 1
        if raw[pos:pos + 1] == b"#":
            pos = raw.index(b"\n", pos) + 1
            continue
        end = pos
        while end < len(raw) and not raw[end:end + 1].isspace():
            end += 1
        try:
            tokens.append(int(raw[pos:end]))
        except ValueError:
            raise DataError(f"{path}: malformed PGM header") from None
        pos = end
    w, h, maxval = tokens
    if maxval != 255:
        raise DataError(f"{path}: only 8-bit PGM maps are read (maxval {maxval})")
    pix = raw[pos + 1:]
    if len(pix) != w * h:
        raise DataError(f"{path}: {len(pix)} pixel bytes for a {w}x{h} image")
    return np.frombuffer(pix, dtype=np.uint8).reshape(h, w)


def load_map(yaml_path) -> MapFile:
    yml = Path(yaml_path)
    try:
        meta = yaml.safe_load(yml.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise DataError(f"{yml}: not a readable map YAML ({e})") from None
    if not isinstance(meta, dict) or not {"image", "resolution", "origin"} <= set(meta):
        raise DataError(f"{yml}: a map YAML needs image, resolution and origin")
    px = _read_pgm(yml.parent / str(meta["image"])).astype(np.float64)
    if meta.get("negate", 0):
        px = 255 - px
    p = (255.0 - px) / 255.0
    data = np.full(px.shape, -1, dtype=np.int8)
    data[p > float(meta.get("occupied_thresh", 0.65))] = 100
    data[p < float(meta.get("free_thresh", 0.196))] = 0
    o = meta["origin"]
    return MapFile(data[::-1].copy(), float(meta["resolution"]), (float(o[0]), float(o[1]), float(o[2])))
