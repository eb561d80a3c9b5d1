"""Depth image to laser scan (depthimage_to_laserscan, Table V) and the height-band projection, against ray casts
of the same geometry."""

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "osmesa")

from irobotics.errors import DataError  # noqa: E402
from irobotics.mapping.scan import band_scan, depth_to_scan, lidar_world, row_scan_world  # noqa: E402
from irobotics.robots.diff_drive.camera import camera_mount, intrinsics_for  # noqa: E402
from irobotics.robots.diff_drive.kinematics import base_matrix  # noqa: E402

CAM = intrinsics_for(80, 60)


def _plane_depth(z0: float) -> np.ndarray:
    return np.full((CAM.height, CAM.width), z0, np.float32)


def test_row_scan_of_a_wall_is_its_ray_cast():
    scan = depth_to_scan(_plane_depth(2.0), CAM, scan_height=3, range_min=0.1, range_max=10.0)
    ok = np.isfinite(scan.ranges)
    assert ok.mean() > 0.9
    # a wall perpendicular to the optical axis at 2 m: range 2 / cos(bearing); bin centres vs pixel bearings differ
    # by under half an increment
    expect = 2.0 / np.cos(scan.angles[ok])
    np.testing.assert_allclose(scan.ranges[ok], expect, rtol=5e-3)


def test_range_limits_and_bad_depth():
    scan = depth_to_scan(_plane_depth(5.0), CAM, 1, 0.3, 3.5)
    assert np.isnan(scan.ranges).all()
    assert np.isnan(depth_to_scan(np.zeros((60, 80), np.float32), CAM).ranges).all()
    with pytest.raises(DataError, match="depth"):
        depth_to_scan(np.ones((60, 81)), CAM)


@pytest.mark.slow
def test_depth_to_scan_against_mujoco_ray_cast():
    import mujoco

    from irobotics.envs.house.layout import generate_house
    from irobotics.envs.house.sim import HouseSim

    house = generate_house(2, 12.0, 8.0, furniture=True)
    T_bc = camera_mount(0.05, 0.3)
    pose = np.array([*house.room((0, 0)).center, 0.7])
    with HouseSim(house, CAM, T_bc, lidar_beams=8, px_per_m=20.0) as sim:
        _, depth = sim.render(pose, noisy=False)
        T = base_matrix(pose) @ T_bc
        scan = depth_to_scan(depth, CAM, scan_height=1, range_min=0.1, range_max=20.0)
        row = int(round(CAM.cy - 0.5))
        geomid = np.array([-1], dtype=np.int32)
        errs = []
        for k in np.nonzero(np.isfinite(scan.ranges))[0][::3]:
            a = scan.angles[k] + np.arctan2(T[1, 2], T[0, 2])
            # the scan row's rays rise or fall slightly with (cy - row); cast along the horizontal bearing at the row's height
            dvec = np.array([np.cos(a), np.sin(a), -(row - CAM.cy) / CAM.fy])
            dist = mujoco.mj_ray(sim.model, sim.data, T[:3, 3], dvec / np.linalg.norm(dvec), None, 1, -1, geomid)
            horiz = dist * np.linalg.norm(dvec[:2]) / np.linalg.norm(dvec)
            errs.append(abs(horiz - scan.ranges[k]))
    assert np.median(errs) < 0.03 and len(errs) > 10


def test_height_band_sees_a_low_box_that_the_row_misses():
    # camera 0.3 m above the floor looking along +x; a 10 cm high box face at x = 1.5 m, floor elsewhere
    T = base_matrix(np.zeros(3)) @ camera_mount(0.0, 0.3)
    v, u = np.mgrid[0:CAM.height, 0:CAM.width].astype(float)
    ray_y = (v - CAM.cy) / CAM.fy  # optical y (down) per unit depth
    floor_z = np.where(ray_y > 0, 0.3 / np.maximum(ray_y, 1e-9), np.inf)  # depth where the ray meets the floor
    box = (ray_y * 1.5 <= 0.3) & (ray_y * 1.5 >= 0.2) & (np.abs((u - CAM.cx) / CAM.fx * 1.5) < 0.3)
    depth = np.where(box, 1.5, floor_z)
    depth = np.where(np.isfinite(depth) & (depth < 6), depth, 0).astype(np.float32)
    row = row_scan_world(depth, CAM, T, scan_height=1, range_min=0.3, range_max=3.5)
    assert not row.hit.any()
    band = band_scan(depth, CAM, T, z_min=0.05, z_max=0.8, range_min=0.3, range_max=3.5, stride=1)
    hits = band.ends_xy[band.hit]
    assert len(hits) > 5 and np.allclose(hits[:, 0], 1.5, atol=0.02)
    assert (~band.hit).any()  # floor beams clear free space


def test_lidar_scan_in_the_world():
    r = np.full(4, np.inf)
    r[0] = 1.0
    s = lidar_world(r, [1.0, 2.0, np.pi / 2], max_range=3.5)
    np.testing.assert_allclose(s.ends_xy[0], [1.0, 3.0], atol=1e-9)
    assert s.hit.tolist() == [True, False, False, False]
    np.testing.assert_allclose(np.linalg.norm(s.ends_xy[1:] - [1.0, 2.0], axis=1), 3.5)
