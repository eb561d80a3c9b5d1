"""The KITTI drive of the gtsam wheel: checksums, layout, and every kind of bad file."""

import shutil

import numpy as np
import pytest

from irobotics.datasets import kitti
from irobotics.errors import DataError


def test_shipped_drive_loads_with_checksums():
    d = kitti.load_kitti()
    assert len(d.imu_t) == 46967 and len(d.gps_t) == 470  # 46968 IMU rows in the file, the first (dt = absolute time) dropped
    assert 470 < d.duration < 472 and 3600 < d.length_m < 3800
    assert np.all(np.diff(d.imu_t) > 0) and np.all(d.imu_dt > 0) and np.all(d.imu_dt[1:] < 0.03)  # [0]: the 1.9 s gap
    assert abs(np.median(d.acc[:, 2]) - 9.8) < 0.5  # z up, specific force


def test_altered_file_is_caught(tmp_path):
    for name in kitti.SHA256:
        shutil.copy(kitti.data_dir() / name, tmp_path / name)
    p = tmp_path / kitti.GPS_FILE
    p.write_text(p.read_text().replace("3.89", "3.88", 1))
    with pytest.raises(DataError, match="SHA-256"):
        kitti.verify(tmp_path)


GOOD_IMU = "Time dt accelX accelY accelZ omegaX omegaY omegaZ\n1.0 0.01 0 0 9.8 0 0 0\n1.01 0.01 0 0 9.8 0 0 0\n"


@pytest.mark.parametrize("text,match", [
    ("", "empty file"),
    ("Time dt ax\n1 2 3\n", "wrong column layout"),
    (GOOD_IMU + "1.005 0.01 0 0 9.8 0 0 0\n", "time stamps must increase"),
    (GOOD_IMU + "1.02 0.01 nan 0 9.8 0 0 0\n", "NaN"),
    (GOOD_IMU + "1.02 0.01 0 0 9.8 0 0\n", "columns"),
    (GOOD_IMU + "1.02 0.01 x 0 9.8 0 0 0\n", "not a number"),
    ("Time dt accelX accelY accelZ omegaX omegaY omegaZ\n", "no data rows"),
])
def test_bad_imu_files(tmp_path, text, match):
    p = tmp_path / "imu.txt"
    p.write_text(text)
    with pytest.raises(DataError, match=match):
        kitti.read_imu(p)


def test_gps_file_and_missing_file(tmp_path):
    p = tmp_path / "gps.txt"
    p.write_text("Time,X,Y,Z\n1,0,0,0\n2,1,1,0\n")
    assert kitti.read_gps(p).shape == (2, 4)
    with pytest.raises(DataError, match="no such file"):
        kitti.read_gps(tmp_path / "none.txt")
    p.write_text("Time,X,Y,Z\n2,0,0,0\n1,1,1,0\n")
    with pytest.raises(DataError, match="gps.txt:3: time stamps"):
        kitti.read_gps(p)
