"""The data readers under attack (issue 40): a gzip bomb, an IDX header whose shape overflows, a binary KITTI file;
then random and mutated bytes (property-based, slow). Each bad file answers one line, a ``DataError`` naming the file
and what is wrong, and nothing else comes out."""

from __future__ import annotations

import gzip
import json
import os
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from irobotics.datasets import kitti, mnist
from irobotics.errors import DataError

ROOT = Path(__file__).resolve().parent.parent


def idx_bytes(array: np.ndarray, code: int = 0x08) -> bytes:
    return bytes([0, 0, code, array.ndim]) + b"".join(int(s).to_bytes(4, "big") for s in array.shape) + array.tobytes()


def idx_bomb(path: Path, inflated: int, shape=(8000, 28, 28)) -> int:
    """A gzip of an IDX header declaring ``shape`` (uint8) followed by ``inflated`` bytes of zeros: about 1 byte in
    1,000 of what it inflates to. Built from one flushed deflate block repeated (a second or so for gigabytes); its CRC
    is left wrong, which a reader that inflates all of it before refusing reports only at the end."""
    header = bytes([0, 0, 8, len(shape)]) + b"".join(int(s).to_bytes(4, "big") for s in shape)
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    head = c.compress(header) + c.flush(zlib.Z_FULL_FLUSH)
    zeros = bytes(1 << 24)
    c.compress(zeros)
    c.flush(zlib.Z_FULL_FLUSH)
    block = c.compress(zeros) + c.flush(zlib.Z_FULL_FLUSH)  # after a full flush the same input gives the same bytes
    n = inflated // len(zeros)
    with open(path, "wb") as f:
        f.write(b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x02\xff" + head)
        for _ in range(n):
            f.write(block)
        f.write(c.flush() + struct.pack("<II", 0, (len(header) + n * len(zeros)) & 0xFFFFFFFF))
    return n * len(zeros)


def one_line_naming(exc: pytest.ExceptionInfo, path: Path) -> str:
    msg = str(exc.value)
    assert "\n" not in msg and str(path) in msg, msg
    return msg


# -- MNIST / IDX ----------------------------------------------------------------------------------------------
MEASURE = """
import json, sys, time
from irobotics.datasets import mnist
from irobotics.errors import DataError

def status(key):
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(key)) / 1024

before, t = status("VmRSS"), time.perf_counter()
try:
    mnist.read_idx(sys.argv[1])
    error = None
except DataError as exc:
    error = str(exc)
print(json.dumps({"seconds": time.perf_counter() - t, "before_mb": before, "peak_mb": status("VmHWM"), "error": error}))
"""


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads the peak RSS from /proc")
def test_a_gzip_bomb_is_refused_in_seconds_within_a_little_memory(tmp_path):
    bomb = tmp_path / "bomb-images-idx3-ubyte.gz"
    inflated = idx_bomb(bomb, 3_200_000_000)
    assert bomb.stat().st_size < 3_500_000 and inflated > 3_100_000_000  # 3 MB that inflate to 3.2 GB
    out = subprocess.run([sys.executable, "-c", MEASURE, str(bomb)], cwd=ROOT, capture_output=True, text=True,
                         timeout=120, env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert out.returncode == 0, out.stderr[-2000:]
    m = json.loads(out.stdout.strip().splitlines()[-1])
    print(m)
    assert m["error"] == (f"{bomb}: IDX header declares shape (8000, 28, 28) (6272000 bytes) but the file holds more "
                          "data than that (altered, or not one IDX file)")
    assert m["seconds"] < 5 and m["peak_mb"] - m["before_mb"] < 200


def test_an_idx_header_whose_shape_product_overflows(tmp_path):
    wraps = (2**31, 2**31, 4)  # 2**64 elements: an int64 product wraps to 0, as many as the file holds
    p = tmp_path / "wraps.idx"
    p.write_bytes(bytes([0, 0, 8, 3]) + b"".join(s.to_bytes(4, "big") for s in wraps))
    with pytest.raises(DataError) as exc:
        mnist.read_idx(p)
    assert one_line_naming(exc, p) == (f"{p}: IDX header declares shape {wraps} ({2**64} bytes) but the file holds 0 "
                                       "bytes of data (truncated or altered)")
    big = (2**32 - 1,) * 3  # 2**96 elements of 4 bytes
    header = bytes([0, 0, 0x0C, 3]) + b"".join(s.to_bytes(4, "big") for s in big)
    plain = tmp_path / "overflow.idx"
    plain.write_bytes(header + bytes(64))
    with pytest.raises(DataError) as exc:
        mnist.read_idx(plain)
    assert one_line_naming(exc, plain).endswith(f"IDX header declares shape {big} ({4 * (2**32 - 1) ** 3} bytes) but "
                                                "the file holds 64 bytes of data (truncated or altered)")
    packed = tmp_path / "overflow.idx.gz"
    packed.write_bytes(gzip.compress(header + bytes(64)))
    with pytest.raises(DataError) as exc:
        mnist.read_idx(packed)
    assert "more than a gzip of" in one_line_naming(exc, packed)


@pytest.mark.parametrize("mangle,message", [
    (lambda z: z[:-12], "is not a valid gzip file (truncated or corrupt): EOFError"),
    (lambda z: z[:30] + bytes([z[30] ^ 0xFF]) + z[31:], "is not a valid gzip file (truncated or corrupt)"),
    (lambda z: z[:-8] + b"\x00\x00\x00\x00" + z[-4:], "is not a valid gzip file (truncated or corrupt): BadGzipFile: CRC check failed"),
    (lambda z: z + b"PK\x03\x04 trailing garbage", "is not a valid gzip file (truncated or corrupt): BadGzipFile"),
    (lambda z: gzip.compress(gzip.decompress(z)[:-5]), "(75 bytes) but the file holds 70 bytes of data (truncated or altered)"),
    (lambda z: gzip.compress(gzip.decompress(z) + b"xx"), "but the file holds more data than that"),
    (lambda z: gzip.compress(b"\x00\x00\x08"), "is not an IDX file (bad magic number '000008')"),
    (lambda z: gzip.compress(b"\x00\x00\x08\x03\x00\x00"), "truncated IDX header (3 dimensions need 16 bytes, the file holds 6)"),
])
def test_broken_gzip_idx_files_answer_one_data_error(tmp_path, mangle, message):
    good = gzip.compress(idx_bytes(np.arange(75, dtype=np.uint8).reshape(3, 5, 5)))
    p = tmp_path / "x.idx.gz"
    p.write_bytes(good)
    assert mnist.read_idx(p).tolist() == np.arange(75).reshape(3, 5, 5).tolist()
    p.write_bytes(mangle(good))
    with pytest.raises(DataError) as exc:
        mnist.read_idx(p)
    assert message in one_line_naming(exc, p)


def test_idx_types_shapes_and_multi_member_gzip_still_read(tmp_path):
    for array, code in [(np.arange(12, dtype=">i4").reshape(3, 4), 0x0C), (np.linspace(0, 1, 6).astype(">f8"), 0x0E),
                        (np.zeros((0, 28, 28), np.uint8), 0x08), (np.arange(-3, 3, dtype=np.int8), 0x09)]:
        raw = idx_bytes(array, code)
        for name, data in [("a.idx", raw), ("a.idx.gz", gzip.compress(raw)),
                           ("b.idx.gz", gzip.compress(raw[:7]) + gzip.compress(raw[7:]))]:
            (tmp_path / name).write_bytes(data)
            got = mnist.read_idx(tmp_path / name)
            assert got.dtype == array.dtype and got.shape == array.shape and np.array_equal(got, array)
    x, y = mnist.load_pair(mnist.DATA_DIR / mnist.IMAGES, mnist.DATA_DIR / mnist.LABELS)
    assert x.shape == (8000, 28, 28) and y.shape == (8000,) and x.dtype == np.uint8


# -- KITTI ----------------------------------------------------------------------------------------------------
GOOD_IMU = "Time dt accelX accelY accelZ omegaX omegaY omegaZ\n1.0 0.01 0 0 9.8 0 0 0\n1.01 0.01 0 0 9.8 0 0 0\n"
GOOD_GPS = "Time,X,Y,Z\n1,0,0,0\n2,1,1,0\n3,2,1.5,0.1\n"


def test_a_binary_kitti_file_is_a_data_error(tmp_path):
    p = tmp_path / "imu.txt"
    p.write_bytes(GOOD_IMU.encode() + b"1.02 0.01 0 0 9.8 \xff\xfe 0 0\n")
    offset = len(GOOD_IMU) + len("1.02 0.01 0 0 9.8 ")
    with pytest.raises(DataError) as exc:
        kitti.read_imu(p)
    assert one_line_naming(exc, p) == f"{p}:4: not a text table (byte 0xff at offset {offset} is not UTF-8; a binary file?)"
    p.write_bytes(gzip.compress(GOOD_GPS.encode()))
    with pytest.raises(DataError) as exc:
        kitti.read_gps(p)
    assert "not a text table (byte 0x8b at offset 1 is not UTF-8" in one_line_naming(exc, p)


def test_kitti_long_bad_values_are_clipped_in_one_line(tmp_path):
    p = tmp_path / "gps.txt"
    p.write_text(GOOD_GPS + "4,1,1," + "x" * 10_000 + "\n")
    with pytest.raises(DataError) as exc:
        kitti.read_gps(p)
    msg = one_line_naming(exc, p)
    assert msg.startswith(f"{p}:5: not a number: 'xxx") and len(msg) < len(str(p)) + 120
    p.write_bytes(b"\xef\xbb\xbf" + GOOD_GPS.encode())  # a byte-order mark is not part of the header
    assert kitti.read_gps(p).shape == (3, 4)


# -- fuzzing: random and mutated bytes, only DataError may come out ------------------------------------------------
@pytest.mark.slow
class TestFuzzedReaders:
    """Property-based: random bytes and mutations of valid files (bytes flipped, inserted, deleted, cut, a header
    field changed) through ``read_idx`` (plain and gzip) and ``read_imu`` / ``read_gps``. A reader returns an array
    of the declared shape or raises a one-line ``DataError`` naming the file; any other exception fails."""

    SETTINGS = settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

    @staticmethod
    def mutate(data: bytes, edits) -> bytes:
        b = bytearray(data)
        for kind, pos, value in edits:
            i = pos % (len(b) + 1)
            if kind == 0 and b:
                b[min(i, len(b) - 1)] ^= value or 1
            elif kind == 1:
                b[i:i] = bytes([value])
            elif kind == 2:
                del b[i: i + 1 + value % 8]
            elif kind == 3:
                del b[i:]
            elif kind == 4 and len(b) >= 8:  # a 4-byte header field (a dimension) set to a random value
                j = 4 + 4 * (pos % max(1, (min(len(b), 16) - 4) // 4))
                b[j: j + 4] = (value * 0x01010101 * (pos % 251 + 1) & 0xFFFFFFFF).to_bytes(4, "big")
        return bytes(b)

    EDITS = st.lists(st.tuples(st.integers(0, 4), st.integers(0, 10_000), st.integers(0, 255)), min_size=1, max_size=6)

    @staticmethod
    def check_idx(path: Path) -> None:
        try:
            out = mnist.read_idx(path)
        except DataError as exc:
            msg = str(exc)
            assert "\n" not in msg and str(path) in msg, msg
        else:  # what it read is what the file holds
            assert isinstance(out, np.ndarray) and out.nbytes <= mnist.MAX_DEFLATE_RATIO * path.stat().st_size + 1024

    @staticmethod
    def check_kitti(read, path: Path) -> None:
        try:
            out = read(path)
        except DataError as exc:
            msg = str(exc)
            assert "\n" not in msg and str(path) in msg and len(msg) < len(str(path)) + 300, msg
        else:
            assert out.ndim == 2 and np.isfinite(out).all() and np.all(np.diff(out[:, 0]) > 0)

    @given(data=st.binary(max_size=2000))
    @SETTINGS
    def test_random_bytes_through_read_idx(self, tmp_path, data):
        p = tmp_path / "random.idx"
        for blob in (data, b"\x1f\x8b" + data, b"\x00\x00" + data[:2] + data):
            p.write_bytes(blob)
            self.check_idx(p)

    @given(edits=EDITS, code=st.sampled_from([0x08, 0x09, 0x0B, 0x0C, 0x0D, 0x0E]), packed=st.booleans())
    @SETTINGS
    def test_mutated_idx_files(self, tmp_path, edits, code, packed):
        dtype = np.dtype(mnist._DTYPES[code])
        good = idx_bytes(np.arange(2 * 3 * 4).astype(dtype).reshape(2, 3, 4), code)
        p = tmp_path / ("m.idx.gz" if packed else "m.idx")
        # mutate the IDX inside the gzip (a well-formed gzip of a bad IDX), and the gzip itself
        p.write_bytes(gzip.compress(self.mutate(good, edits)) if packed else self.mutate(good, edits))
        self.check_idx(p)
        if packed:
            p.write_bytes(self.mutate(gzip.compress(good), edits))
            self.check_idx(p)

    @given(data=st.binary(max_size=3000))
    @SETTINGS
    def test_random_bytes_through_the_kitti_readers(self, tmp_path, data):
        p = tmp_path / "random.txt"
        for blob in (data, GOOD_IMU.encode() + data, GOOD_GPS.encode() + data):
            p.write_bytes(blob)
            self.check_kitti(kitti.read_imu, p)
            self.check_kitti(kitti.read_gps, p)

    @given(edits=EDITS, text=st.text(alphabet=st.sampled_from(list("0123456789.,-+eE naNinf\t\r\n\x00\u2028")), max_size=80))
    @SETTINGS
    def test_mutated_kitti_files(self, tmp_path, edits, text):
        for read, good in ((kitti.read_imu, GOOD_IMU), (kitti.read_gps, GOOD_GPS)):
            p = tmp_path / "m.txt"
            p.write_bytes(self.mutate((good + text).encode(), edits))
            self.check_kitti(read, p)
