"""MNIST digits for the FSS-CNN digit experiment (Hwang and Hwang 2019, Simulation 2).

* :func:`read_idx` reads any IDX file (gzip-compressed or plain), checking the magic number, the
  declared shape against the file size, and raising :class:`irobotics.errors.DataError` (naming the
  file) on anything missing, truncated or malformed.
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


def read_idx(path: str | Path) -> np.ndarray:
    """Read one IDX file (``.gz`` or plain) into an array of its declared shape and type."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"IDX file not found: {path}")
    raw = path.read_bytes()
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as exc:
            raise DataError(f"{path} is not a valid gzip file (truncated?): {exc}") from exc
    if len(raw) < 4 or raw[0] != 0 or raw[1] != 0 or raw[2] not in _DTYPES or raw[3] == 0:
        raise DataError(f"{path} is not an IDX file (bad magic number {raw[:4].hex()!r})")
    ndim, dtype = raw[3], np.dtype(_DTYPES[raw[2]])
    header = 4 + 4 * ndim
    if len(raw) < header:
        raise DataError(f"{path}: truncated IDX header")
    shape = tuple(int.from_bytes(raw[4 + 4 * i: 8 + 4 * i], "big") for i in range(ndim))
    expected = int(np.prod(shape)) * dtype.itemsize
    if len(raw) - header != expected:
        raise DataError(f"{path}: IDX header declares shape {shape} ({expected} bytes) but the file holds "
                        f"{len(raw) - header} bytes of data (truncated or altered)")
    return np.frombuffer(raw, dtype=dtype, offset=header).reshape(shape)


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
