"""RGB-D sequences in the TUM RGB-D benchmark format (Sturm et al., IROS 2012), read and written.

A sequence folder holds ``rgb/`` (8-bit colour PNG), ``depth/`` (16-bit PNG, ``depth_factor`` = 5000 units
per metre, 0 = no depth), ``rgb.txt`` and ``depth.txt`` (``timestamp filename``), ``associations.txt``
(``t_rgb rgb/... t_depth depth/...``, the output of the benchmark's associate.py) and ``groundtruth.txt``
(``timestamp tx ty tz qx qy qz qw``: the camera's optical frame in the world). Other RGB-D SLAM tools and
evo read it as it is. :func:`write_sequence` writes into a temporary folder renamed into place at the end
(nothing half written); :func:`read_sequence` reads any TUM-format folder (``associations.txt`` when present,
else rgb and depth matched by nearest timestamp within ``max_dt``), and every frame is checked on load (size,
channels, depth type) with an error naming the file.
"""

from __future__ import annotations

import shutil
import uuid
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from irobotics.errors import DataError

DEPTH_FACTOR = 5000.0


def matrix_to_tum(T: np.ndarray) -> list[float]:
    """tx ty tz qx qy qz qw of a 4x4 pose."""
    q = Rotation.from_matrix(T[:3, :3]).as_quat()
    return [*T[:3, 3].tolist(), *q.tolist()]


def tum_to_matrix(row) -> np.ndarray:
    row = np.asarray(row, dtype=float)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(row[3:7]).as_matrix()
    T[:3, 3] = row[:3]
    return T


def write_trajectory(path: Path, stamps, poses) -> Path:
    """A TUM trajectory file (``timestamp tx ty tz qx qy qz qw``) of 4x4 poses; non-finite poses are refused."""
    path = Path(path)
    rows = []
    for t, T in zip(stamps, poses):
        T = np.asarray(T, dtype=float)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise DataError(f"{path.name}: pose at t={t} is not a finite 4x4 matrix")
        rows.append(f"{float(t):.6f} " + " ".join(f"{v:.7f}" for v in matrix_to_tum(T)))
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:6]}.tmp")
    tmp.write_text("# timestamp tx ty tz qx qy qz qw\n" + "\n".join(rows) + "\n")
    tmp.replace(path)
    return path


def read_trajectory(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(stamps (N,), poses (N, 4, 4)) of a TUM trajectory file."""
    path = Path(path)
    stamps, poses = [], []
    for k, line in enumerate(path.read_text().splitlines()):
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split()
        try:
            vals = [float(v) for v in parts]
        except ValueError:
            raise DataError(f"{path}: line {k + 1} is not 8 numbers: {line[:60]!r}") from None
        if len(vals) != 8 or not np.isfinite(vals).all():
            raise DataError(f"{path}: line {k + 1} needs 8 finite numbers (timestamp tx ty tz qx qy qz qw)")
        stamps.append(vals[0])
        poses.append(tum_to_matrix(vals[1:]))
    return np.array(stamps), np.array(poses).reshape(-1, 4, 4)


def _read_list(path: Path) -> list[tuple[float, str]]:
    out = []
    for k, line in enumerate(path.read_text().splitlines()):
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split()
        try:
            out.append((float(parts[0]), parts[1]))
        except (ValueError, IndexError):
            raise DataError(f"{path}: line {k + 1} is not 'timestamp filename'") from None
    return out


@dataclass
class TUMSequence:
    root: Path
    stamps: np.ndarray  # rgb timestamps of the associated frames
    rgb_files: list
    depth_files: list
    depth_stamps: np.ndarray
    groundtruth: np.ndarray | None  # (N, 4, 4) camera poses at the frames (nearest ground-truth stamp), or None
    depth_factor: float = DEPTH_FACTOR

    def __len__(self) -> int:
        return len(self.stamps)

    def frame(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(rgb (H, W, 3) uint8, depth (H, W) float32 metres, 0 = no depth) of frame ``i``."""
        rp, dp = self.root / self.rgb_files[i], self.root / self.depth_files[i]
        bgr = cv2.imread(str(rp), cv2.IMREAD_COLOR)
        if bgr is None:
            raise DataError(f"{rp}: not a readable image")
        d = cv2.imread(str(dp), cv2.IMREAD_UNCHANGED)
        if d is None:
            raise DataError(f"{dp}: not a readable image")
        if d.ndim != 2 or d.dtype != np.uint16:
            raise DataError(f"{dp}: depth must be a single-channel 16-bit PNG, got {d.dtype} with shape {d.shape}")
        if d.shape != bgr.shape[:2]:
            raise DataError(f"{dp}: depth {d.shape[1]}x{d.shape[0]} and rgb {bgr.shape[1]}x{bgr.shape[0]} differ in size")
        return bgr[..., ::-1].copy(), d.astype(np.float32) / self.depth_factor


def read_sequence(root, max_dt: float = 0.02, depth_factor: float = DEPTH_FACTOR) -> TUMSequence:
    root = Path(root)
    if not root.is_dir():
        raise DataError(f"{root}: no such sequence folder")
    assoc = root / "associations.txt"
    if assoc.is_file():
        rows = []
        for k, line in enumerate(assoc.read_text().splitlines()):
            if not line.strip() or line.startswith("#"):
                continue
            p = line.split()
            try:
                rows.append((float(p[0]), p[1], float(p[2]), p[3]))
            except (ValueError, IndexError):
                raise DataError(f"{assoc}: line {k + 1} is not 't_rgb rgb_file t_depth depth_file'") from None
    else:
        for name in ("rgb.txt", "depth.txt"):
            if not (root / name).is_file():
                raise DataError(f"{root}: neither associations.txt nor {name}")
        rgb, depth = _read_list(root / "rgb.txt"), _read_list(root / "depth.txt")
        if not depth:
            raise DataError(f"{root / 'depth.txt'}: no depth frames")
        dt = np.array([t for t, _ in depth])
        rows = []
        for t, f in rgb:
            j = int(np.argmin(np.abs(dt - t)))
            if abs(dt[j] - t) <= max_dt:
                rows.append((t, f, dt[j], depth[j][1]))
    if not rows:
        raise DataError(f"{root}: no rgb frame has a depth frame within {max_dt} s")
    bad = [r for r in rows if abs(r[0] - r[2]) > max_dt]
    if bad:
        raise DataError(f"{root}: rgb {bad[0][1]} (t={bad[0][0]}) and depth {bad[0][3]} (t={bad[0][2]}) are "
                        f"{abs(bad[0][0] - bad[0][2]):.3f} s apart (more than {max_dt} s)")
    stamps = np.array([r[0] for r in rows])
    gt = None
    if (root / "groundtruth.txt").is_file():
        gs, gp = read_trajectory(root / "groundtruth.txt")
        if len(gs):
            idx = np.clip(np.searchsorted(gs, stamps), 0, len(gs) - 1)
            prev = np.clip(idx - 1, 0, len(gs) - 1)
            idx = np.where(np.abs(gs[prev] - stamps) < np.abs(gs[idx] - stamps), prev, idx)
            gt = gp[idx]
    return TUMSequence(root, stamps, [r[1] for r in rows], [r[3] for r in rows], np.array([r[2] for r in rows]), gt, depth_factor)


class SequenceWriter:
    """Writes frames into ``<root>.tmp-*`` and renames it to ``root`` on :meth:`close` (nothing half written)."""

    def __init__(self, root, depth_factor: float = DEPTH_FACTOR):
        self.root = Path(root)
        self.tmp = self.root.with_name(f".{self.root.name}.{uuid.uuid4().hex[:6]}.tmp")
        (self.tmp / "rgb").mkdir(parents=True)
        (self.tmp / "depth").mkdir()
        self.depth_factor = depth_factor
        self.rows: list[tuple[float, np.ndarray]] = []

    def add(self, t: float, rgb: np.ndarray, depth: np.ndarray, T_world_cam: np.ndarray) -> None:
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise DataError(f"rgb at t={t}: expected (H, W, 3) uint8, got {rgb.dtype} {rgb.shape}")
        if depth.shape != rgb.shape[:2]:
            raise DataError(f"depth at t={t}: size {depth.shape} differs from rgb {rgb.shape[:2]}")
        name = f"{t:.6f}.png"
        cv2.imwrite(str(self.tmp / "rgb" / name), rgb[..., ::-1], [cv2.IMWRITE_PNG_COMPRESSION, 1])
        d = np.clip(np.nan_to_num(depth, nan=0.0) * self.depth_factor, 0, 65535).round().astype(np.uint16)
        cv2.imwrite(str(self.tmp / "depth" / name), d, [cv2.IMWRITE_PNG_COMPRESSION, 1])
        self.rows.append((float(t), np.asarray(T_world_cam, dtype=float)))

    def close(self, extra: dict | None = None) -> Path:
        """Write the lists, ``extra`` arrays as ``NAME.npy`` and move the folder into place."""
        names = [f"{t:.6f}" for t, _ in self.rows]
        head = "# timestamp filename\n"
        (self.tmp / "rgb.txt").write_text("# color images\n" + head + "".join(f"{n} rgb/{n}.png\n" for n in names))
        (self.tmp / "depth.txt").write_text("# depth maps\n" + head + "".join(f"{n} depth/{n}.png\n" for n in names))
        (self.tmp / "associations.txt").write_text("".join(f"{n} rgb/{n}.png {n} depth/{n}.png\n" for n in names))
        write_trajectory(self.tmp / "groundtruth.txt", [t for t, _ in self.rows], [T for _, T in self.rows])
        for key, arr in (extra or {}).items():
            np.save(self.tmp / f"{key}.npy", np.asarray(arr), allow_pickle=False)
        if self.root.exists():
            shutil.rmtree(self.root)
        self.tmp.replace(self.root)
        return self.root

    def abort(self) -> None:
        shutil.rmtree(self.tmp, ignore_errors=True)
