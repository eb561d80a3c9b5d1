"""The KITTI drive shipped in the ``gtsam`` wheel (``gtsam/Data``): 100 Hz IMU and 1 Hz OXTS positions.

* ``KittiEquivBiasedImu.txt``: ``Time dt accelX accelY accelZ omegaX omegaY omegaZ`` (space separated, one header
  line); specific force (m/s^2) and angular rate (rad/s) in the body frame (x forward, y left, z up, gravity
  ``+9.8`` on ``accelZ`` at rest), with the biases of a consumer IMU ("biased"). The first row's ``dt`` is its
  absolute time (no previous sample) and the log has a 1.9 s gap after it: :func:`load_kitti` drops that row.
* ``KittiGps_converted.txt``: ``Time,X,Y,Z`` (comma separated, one header line): the OXTS (RTK GPS/INS)
  positions converted to local east-north-up metres, 470 epochs over 471 s, about 3.7 km.

The files come from the installed package (GTSAM, BSD license; the drive is from the KITTI raw data, CC BY-NC-SA
3.0) and are verified against the SHA-256 digests in ``SHA256`` before they are parsed. :func:`read_imu` and
:func:`read_gps` parse any file of these layouts (a user's own log) and raise :class:`irobotics.errors.DataError`
naming the file and the line for an empty file, a file that is not UTF-8 text (a binary one), a wrong column layout,
a non-numeric or non-finite value and time stamps that do not increase.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from irobotics.checkpoint import sha256_file
from irobotics.errors import DataError

IMU_FILE = "KittiEquivBiasedImu.txt"
GPS_FILE = "KittiGps_converted.txt"
IMU_HEADER = ("Time", "dt", "accelX", "accelY", "accelZ", "omegaX", "omegaY", "omegaZ")
GPS_HEADER = ("Time", "X", "Y", "Z")
# digests of the files of gtsam 4.3.0 (the version constraints.txt pins)
SHA256 = {
    IMU_FILE: "90264418a69979eccd6d84eb69560225dff544bf6affe353ea37bb70d4ecf38a",
    GPS_FILE: "aa6f2a1332a40e8cbcd071de650f6b62fc58253e8bef83c8efeb51548dc9102c",
}
GRAVITY = 9.8  # m/s^2, the value GTSAM's KITTI example uses with this log


@dataclass(frozen=True)
class KittiDrive:
    """The drive as arrays. ``imu_t`` (N,), ``imu_dt`` (N,), ``acc`` (N, 3), ``gyro`` (N, 3); ``gps_t`` (M,),
    ``gps_xyz`` (M, 3): the OXTS positions (ground truth) in local ENU metres."""

    imu_t: np.ndarray
    imu_dt: np.ndarray
    acc: np.ndarray
    gyro: np.ndarray
    gps_t: np.ndarray
    gps_xyz: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.gps_t[-1] - self.gps_t[0])

    @property
    def length_m(self) -> float:
        return float(np.linalg.norm(np.diff(self.gps_xyz[:, :2], axis=0), axis=1).sum())

    def slice(self, t0: float, t1: float) -> "KittiDrive":
        """The part of the drive with time stamps in ``[t0, t1]``."""
        mi = (self.imu_t >= t0) & (self.imu_t <= t1)
        mg = (self.gps_t >= t0) & (self.gps_t <= t1)
        if mg.sum() < 2 or mi.sum() < 2:
            raise DataError(f"KITTI slice [{t0}, {t1}] holds {mg.sum()} GPS and {mi.sum()} IMU rows (need 2 of each)")
        return KittiDrive(self.imu_t[mi], self.imu_dt[mi], self.acc[mi], self.gyro[mi], self.gps_t[mg], self.gps_xyz[mg])


def data_dir() -> Path:
    """``gtsam/Data`` of the installed gtsam wheel."""
    try:
        import gtsam
    except ImportError as exc:  # pragma: no cover - gtsam is a dependency
        raise DataError("the KITTI drive ships with the gtsam package, which is not installed") from exc
    return Path(gtsam.__file__).resolve().parent / "Data"


def verify(directory: str | Path | None = None) -> None:
    """Check both files against :data:`SHA256`; ``DataError`` names a missing or altered file."""
    directory = Path(directory) if directory is not None else data_dir()
    for name, digest in SHA256.items():
        path = directory / name
        if not path.is_file():
            raise DataError(f"{path} is missing: the installed gtsam wheel does not ship the KITTI drive")
        actual = sha256_file(path)
        if actual != digest:
            raise DataError(f"{path} does not match its SHA-256 (altered, or another gtsam version): expected "
                            f"{digest[:12]}..., got {actual[:12]}...")


def _clip(value, n: int = 80) -> str:
    """``repr(value)`` (one line) cut to about ``n`` characters."""
    r = repr(value)
    return r if len(r) <= n else r[: n - 3] + "..."


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _read_table(path: Path, header: tuple[str, ...], sep: str | None) -> np.ndarray:
    if not path.is_file():
        raise DataError(f"{path}: no such file")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise DataError(f"{path}: cannot read it: {exc.strerror or exc}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise DataError(f"{path}:{line}: not a text table (byte 0x{raw[exc.start]:02x} at offset {exc.start} is not "
                        "UTF-8; a binary file?)") from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise DataError(f"{path}: empty file (expected the header {' '.join(header)!r})")
    got = tuple(c.strip() for c in (lines[0].split(sep) if sep else lines[0].split()))
    if got != header:
        raise DataError(f"{path}: wrong column layout: header {_clip(got)}, expected {header!r}")
    rows = []
    for no, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(sep) if sep else line.split()
        if len(cells) != len(header):
            raise DataError(f"{path}:{no}: {len(cells)} columns, expected {len(header)} ({', '.join(header)})")
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            bad = next(c for c in cells if not _is_number(c))
            raise DataError(f"{path}:{no}: not a number: {_clip(bad.strip())}") from None
        if not all(np.isfinite(vals)):
            raise DataError(f"{path}:{no}: NaN or infinite value in {_clip(line.strip())}")
        rows.append(vals)
    if not rows:
        raise DataError(f"{path}: no data rows after the header")
    arr = np.asarray(rows, dtype=float)
    bad = np.flatnonzero(np.diff(arr[:, 0]) <= 0)
    if bad.size:
        i = int(bad[0])
        raise DataError(f"{path}:{i + 3}: time stamps must increase: {float(arr[i + 1, 0])!r} is not after "
                        f"{float(arr[i, 0])!r} (the row before)")
    return arr


def read_imu(path: str | Path) -> np.ndarray:
    """The IMU table (N, 8) of a file in the layout of ``KittiEquivBiasedImu.txt``."""
    return _read_table(Path(path), IMU_HEADER, None)


def read_gps(path: str | Path) -> np.ndarray:
    """The position table (M, 4) of a file in the layout of ``KittiGps_converted.txt``."""
    return _read_table(Path(path), GPS_HEADER, ",")


def load_kitti(directory: str | Path | None = None, *, verify_checksums: bool = True) -> KittiDrive:
    """The shipped drive (checksums verified), or files of the same names in ``directory``."""
    directory = Path(directory) if directory is not None else data_dir()
    if verify_checksums:
        verify(directory)
    imu = read_imu(directory / IMU_FILE)
    gps = read_gps(directory / GPS_FILE)
    if len(imu) > 1 and imu[0, 1] > 1.0:  # the first row's dt is an absolute time: no previous sample
        imu = imu[1:]
    return KittiDrive(imu[:, 0].copy(), imu[:, 1].copy(), imu[:, 2:5].copy(), imu[:, 5:8].copy(),
                      gps[:, 0].copy(), gps[:, 1:4].copy())
