"""MNIST digits for the FSS-CNN digit experiment (Hwang and Hwang 2019, Simulation 2).

* :func:`read_idx` reads any IDX file (gzip-compressed or plain), checking the magic number, the
  declared shape against the file size, and raising :class:`irobotics.errors.DataError` (naming the
  file) on anything missing, truncated or malformed. A gzip file is inflated as a stream into an array of
  the size its IDX header declares and refused as soon as it holds more (a "gzip bomb" costs the bytes its
  header declares, no more), or when the header declares more than a gzip of its size can inflate to.
* :func:`load_vendored` reads the vendored ``data/mnist/`` copy after verifying both files against
  ``data/mnist/SHA256SUMS``, and returns the fixed split: images 0..5999 are the training pool,
  6000..7999 the held-out test set (``TRAIN_POOL``, ``HELD_OUT``).
* :func:`load_pair` reads any IDX image/label pair (e.g. the 2,000 MNIST test images that are not
  vendored) for ``data.test_images=PATH data.test_labels=PATH``.
* :func:`to_patterns` turns 28x28 uint8 digits into the 19x19 binary patterns of the paper: crop the
  central 26x26 (MNIST digits sit in a 20x20 box centred by mass in the 28x28 frame; a 24x24 crop clipped strokes), resize with
  OpenCV ``INTER_AREA`` (pixel-area averaging) and binarize at ``threshold`` (0.4 of full intensity).
  Images of any other square size are resized directly.
"""

from __future__ import annotations

import gzip
import math
import zlib
from pathlib import Path

import numpy as np

from irobotics.datasets.checksums import verify_sha256sums
from irobotics.errors import DataError

ROOT = Path(__file__).resolve().parents[2]
DATA_DIR = ROOT / "data" / "mnist"
IMAGES = "mnist8k-images-idx3-ubyte.gz"
LABELS = "mnist8k-labels-idx1-ubyte.gz"
TRAIN_POOL = slice(0, 6000)
HELD_OUT = slice(6000, 8000)
SIZE = 19
_DTYPES = {0x08: np.uint8, 0x09: np.int8, 0x0B: ">i2", 0x0C: ">i4", 0x0D: ">f4", 0x0E: ">f8"}


def verify_checksums(directory: str | Path = DATA_DIR) -> None:
    """Check the vendored MNIST copy against ``directory/SHA256SUMS`` (see :mod:`irobotics.datasets.checksums`)."""
    verify_sha256sums(directory, what="MNIST")


MAX_DEFLATE_RATIO = 1032  # the most deflate inflates one byte to (258-byte matches in 2 bits, about 1032:1)
_CHUNK = 1 << 20


def _idx_header(path: Path, f) -> tuple[np.dtype, tuple[int, ...], int]:
    """The dtype, shape and header size of the IDX stream ``f`` (read up to the end of its header)."""
    magic = f.read(4)
    if len(magic) < 4 or magic[0] != 0 or magic[1] != 0 or magic[2] not in _DTYPES or magic[3] == 0:
        raise DataError(f"{path} is not an IDX file (bad magic number {magic.hex()!r})")
    ndim, dtype = magic[3], np.dtype(_DTYPES[magic[2]])
    dims = f.read(4 * ndim)
    if len(dims) < 4 * ndim:
        raise DataError(f"{path}: truncated IDX header ({ndim} dimensions need {4 + 4 * ndim} bytes, the file holds "
                        f"{4 + len(dims)})")
    shape = tuple(int.from_bytes(dims[4 * i: 4 * i + 4], "big") for i in range(ndim))
    return dtype, shape, 4 + 4 * ndim


def read_idx(path: str | Path) -> np.ndarray:
    """Read one IDX file (``.gz`` or plain) into an array of its declared shape and type; a :class:`DataError` naming
    the file for anything that is not one whole IDX file. A gzip is inflated as a stream and never beyond the size
    its header declares (see the module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"IDX file not found: {path}")
    size, packed = path.stat().st_size, False
    try:
        with open(path, "rb") as raw:
            packed = raw.read(2) == b"\x1f\x8b"
            raw.seek(0)
            f = gzip.GzipFile(fileobj=raw, mode="rb") if packed else raw
            try:
                return _read_idx_stream(path, f, size, packed)
            finally:
                if packed:
                    f.close()
    except (OSError, EOFError, zlib.error) as exc:
        if packed:
            raise DataError(f"{path} is not a valid gzip file (truncated or corrupt): "
                            f"{type(exc).__name__}: {exc}") from None
        raise DataError(f"{path}: cannot read it: {exc}") from None


def _read_idx_stream(path: Path, f, size: int, packed: bool) -> np.ndarray:
    dtype, shape, header = _idx_header(path, f)
    expected = math.prod(shape) * dtype.itemsize  # Python integers: a product of 4-byte dims never overflows
    what = f"IDX header declares shape {shape} ({expected} bytes)"
    if not packed and size - header != expected:
        raise DataError(f"{path}: {what} but the file holds {size - header} bytes of data (truncated or altered)")
    if packed and expected + header > MAX_DEFLATE_RATIO * size + 1024:
        raise DataError(f"{path}: {what}, more than a gzip of {size} bytes can hold (at most about "
                        f"{MAX_DEFLATE_RATIO} times its size): truncated or altered")
    try:
        out = np.empty(expected, np.uint8)  # its pages are only taken as the data arrives
    except MemoryError:
        raise DataError(f"{path}: {what}, more than this machine can hold") from None
    view, got = memoryview(out), 0
    while got < expected:
        n = f.readinto(view[got: got + _CHUNK])
        if not n:
            raise DataError(f"{path}: {what} but the file holds {got} bytes of data (truncated or altered)")
        got += n
    if f.read(1):
        raise DataError(f"{path}: {what} but the file holds more data than that (altered, or not one IDX file)")
    return out.view(dtype).reshape(shape)


def load_pair(images: str | Path, labels: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """An IDX image file (N, H, W) and its label file (N,) with labels 0..9."""
    x, y = read_idx(images), read_idx(labels)
    if x.ndim != 3 or x.shape[1] != x.shape[2]:
        raise DataError(f"{images}: expected square images of shape (N, H, W), got {x.shape}")
    if y.ndim != 1 or len(y) != len(x):
        raise DataError(f"{labels}: expected {len(x)} labels of shape (N,), got {y.shape}")
    y = y.astype(np.int64)
    if y.size and (y.min() < 0 or y.max() > 9):
        raise DataError(f"{labels}: digit labels must be 0..9, got values in [{y.min()}, {y.max()}]")
    return x, y


def to_patterns(images: np.ndarray, threshold: float = 0.4, size: int = SIZE) -> np.ndarray:
    """(N, H, W) grey images -> (N, size, size) bool patterns (see the module docstring)."""
    import cv2

    images = np.asarray(images)
    if images.ndim != 3:
        raise DataError(f"expected images of shape (N, H, W), got {images.shape}")
    scale = 255.0 if images.dtype == np.uint8 or images.max(initial=0) > 1 else 1.0
    if images.shape[1:] == (28, 28):
        images = images[:, 1:27, 1:27]
    out = np.empty((len(images), size, size), bool)
    for i, im in enumerate(images):
        small = cv2.resize(im.astype(np.float32) / scale, (size, size), interpolation=cv2.INTER_AREA)
        out[i] = small >= threshold
    return out


def load_vendored(directory: str | Path = DATA_DIR, threshold: float = 0.4) -> dict[str, np.ndarray]:
    """The vendored 8,000 digits as 19x19 patterns: ``train_x, train_y`` (pool) and ``test_x, test_y``."""
    directory = Path(directory)
    verify_checksums(directory)
    x, y = load_pair(directory / IMAGES, directory / LABELS)
    if len(x) != 8000:
        raise DataError(f"{directory / IMAGES}: expected the 8,000 vendored digits, got {len(x)}")
    p = to_patterns(x, threshold)
    return {"train_x": p[TRAIN_POOL], "train_y": y[TRAIN_POOL], "test_x": p[HELD_OUT], "test_y": y[HELD_OUT]}


def load_test_pair(images: str | Path, labels: str | Path, threshold: float = 0.4) -> tuple[np.ndarray, np.ndarray]:
    """Any IDX image/label pair as 19x19 patterns (no checksum: the files are the user's)."""
    x, y = load_pair(images, labels)
    return to_patterns(x, threshold), y
