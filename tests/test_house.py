"""The house world: deterministic layouts, ground-truth occupancy, the tour, the robot's kinematics, the depth
noise model and the camera's intrinsics against MuJoCo's own ray casts."""

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "osmesa")

from irobotics.envs.house.ground_truth import ground_truth_grid  # noqa: E402
from irobotics.envs.house.layout import TOUR_CYCLE, generate_house  # noqa: E402
from irobotics.envs.house.tour import TourConfig, path_length, run_tour  # noqa: E402
from irobotics.errors import ConfigError  # noqa: E402
from irobotics.robots.diff_drive.camera import camera_mount, intrinsics_for  # noqa: E402
from irobotics.robots.diff_drive.depth_noise import DepthNoise  # noqa: E402
from irobotics.robots.diff_drive.kinematics import DiffDrive, base_matrix  # noqa: E402


def test_houses_are_deterministic_and_differ_by_seed():
    a, b, c = generate_house(4), generate_house(4), generate_house(5)
    assert a.parts == b.parts and a.parts != c.parts
    assert len(a.rooms) == 6 and len(a.doors) >= 6
    cats = {p.category for p in a.parts}
    assert {"wall", "table", "cabinet", "bin", "low"} <= cats
    for p in a.parts:
        assert -0.1 <= p.center[0] <= 15.1 and -0.1 <= p.center[1] <= 10.1
    with pytest.raises(ConfigError, match="house_length"):
        generate_house(0, 8.0, 10.0)


def test_ground_truth_grid_marks_what_lies_in_the_band():
    h = generate_house(4)
    g = ground_truth_grid(h, 0.05, 0.05, 0.8)
    table_top = next(p for p in h.parts if p.category == "table")
    i = int((table_top.center[1] - g.origin[1]) / 0.05)
    j = int((table_top.center[0] - g.origin[0]) / 0.05)
    assert g.occupied[i, j] and g.obstacle[i, j]  # the top (0.72-0.78 m) is in the band
    low_band = ground_truth_grid(h, 0.05, 0.05, 0.5)
    assert not low_band.occupied[i, j]  # a band under the top sees between the legs
    assert g.occupied[8:12, 10:-10].any(axis=0).all()  # the outer wall along y = 0 (the grid starts 0.5 m outside)
    c = h.room((0, 0)).center
    assert g.interior[int((c[1] + 0.5) / 0.05), int((c[0] + 0.5) / 0.05)]
    assert (g.surface <= g.occupied).all() and g.surface.sum() < g.occupied.sum()


def test_tour_visits_every_room_with_a_loop_and_no_collision():
    from scipy import ndimage

    h = generate_house(4)
    poses, cmds = run_tour(h, TourConfig())
    assert 30 <= path_length(poses) <= 45
    for ij in TOUR_CYCLE:
        assert np.min(np.linalg.norm(poses[:, :2] - h.room(ij).center, axis=1)) < 0.1
    start = poses[0, :2]
    far = np.nonzero(np.linalg.norm(poses[:, :2] - start, axis=1) > 5)[0]
    assert np.min(np.linalg.norm(poses[far[-1]:, :2] - start, axis=1)) < 0.1  # back at the start after going away
    g = ground_truth_grid(h)
    clearance = ndimage.distance_transform_edt(~g.occupied) * 0.05
    ii = ((poses[:, 1] - g.origin[1]) / 0.05).astype(int)
    jj = ((poses[:, 0] - g.origin[0]) / 0.05).astype(int)
    assert clearance[ii, jj].min() > DiffDrive().radius
    assert np.abs(cmds[:, 0]).max() <= TourConfig().v + 1e-9 and np.abs(cmds[:, 1]).max() <= TourConfig().omega_max + 1e-9


def test_diff_drive_kinematics():
    r = DiffDrive()
    np.testing.assert_allclose(r.step([0, 0, 0], 0.5, 0.0, 2.0), [1.0, 0.0, 0.0], atol=1e-12)
    p = r.step([0, 0, 0], 0.5, 0.5, 2 * np.pi)  # half a circle of radius 1
    np.testing.assert_allclose(p, [0.0, 2.0, np.pi], atol=1e-9)
    v, w = r.saturate(5.0, 0.0)
    assert v == pytest.approx(r.wheel_speed_max * r.wheel_radius)


def test_depth_noise_grows_with_the_square_of_depth():
    rng = np.random.default_rng(0)
    n = DepthNoise(subpixel=0.0, dropout=0.0)
    z1 = n.apply(np.full((200, 200), 1.0, np.float32), rng)
    z4 = n.apply(np.full((200, 200), 4.0, np.float32), rng)
    s1, s4 = z1.std(), z4.std()
    assert s1 == pytest.approx(0.0012 + 0.0019 * 0.36, rel=0.1) and s4 == pytest.approx(0.0012 + 0.0019 * 3.6 ** 2, rel=0.1)
    q = DepthNoise(a=0.0, b=0.0, dropout=0.0).apply(np.full((4, 4), 3.0, np.float32), rng)
    d = 30.81 / q[0, 0]
    assert abs(d * 8 - round(d * 8)) < 1e-3  # a whole number of 1/8 px disparity steps
    far = DepthNoise().apply(np.full((4, 4), 7.0, np.float32), rng)
    assert (far == 0).all()
    edge = np.ones((20, 20), np.float32)
    edge[:, 10:] = 3.0
    e = DepthNoise(edge_dropout=1.0, dropout=0.0).apply(edge, rng)
    assert (e[:, 9:11] == 0).all() and (e[:, :8] > 0).all()


@pytest.mark.slow
def test_camera_intrinsics_and_depth_against_mujoco_ray_cast():
    import mujoco

    from irobotics.envs.house.sim import HouseSim

    h = generate_house(4)
    cam = intrinsics_for(80, 60)
    T_bc = camera_mount(0.05, 0.3, 0.1)
    pose = np.array([*h.room((1, 0)).center, 1.0])
    with HouseSim(h, cam, T_bc, lidar_beams=8, px_per_m=20.0) as sim:
        _, depth = sim.render(pose, noisy=False)
        T = base_matrix(pose) @ T_bc
        geomid = np.array([-1], dtype=np.int32)
        errs = []
        for v in range(3, 60, 9):
            for u in range(3, 80, 11):
                ray = np.array([(u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0])  # optical frame, z = 1
                dw = T[:3, :3] @ ray
                dist = mujoco.mj_ray(sim.model, sim.data, T[:3, 3], dw / np.linalg.norm(dw), None, 1, -1, geomid)
                if dist > 0 and depth[v, u] > 0:
                    errs.append(abs(dist / np.linalg.norm(ray) - depth[v, u]))
        ranges = sim.lidar(pose, noisy=False)
    assert len(errs) > 30 and np.median(errs) < 0.01  # pixel (u, v) at depth z is the ray cast's point
    assert np.isfinite(ranges).any()


@pytest.mark.slow
def test_lidar_has_no_phantom_returns_at_its_cutoff():
    from irobotics.envs.house.config import HouseConfig
    from irobotics.envs.house.record import lidar_scans

    h = generate_house(4)
    pose = np.array([*h.room((1, 0)).center, 0.0])
    r = lidar_scans(HouseConfig(lidar_sigma=0.0), h, pose[None], 0)[0]
    assert np.isinf(r).any() and np.isfinite(r).any()  # rooms are wider than 3.5 m: some beams see nothing
    assert np.nanmax(np.where(np.isfinite(r), r, np.nan)) < 3.5
