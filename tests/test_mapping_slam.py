"""The visual SLAM pieces: PnP on synthetic correspondences with a known pose, pose-graph loop closure on a synthetic
loop, place recognition, tracking loss and bad input."""

import numpy as np
import pytest

from irobotics.errors import DataError
from irobotics.mapping.config import SlamConfig
from irobotics.mapping.frontend import Features, RGBDSlam
from irobotics.mapping.place_recognition import BinaryVocabulary, PlaceDatabase
from irobotics.mapping.pose_graph import PoseGraph
from irobotics.mapping.tf import camera_to_base, inverse, planar
from irobotics.robots.diff_drive.camera import camera_mount, intrinsics_for

CAM = intrinsics_for(640, 480)


def _rot(axis, a):
    c, s = np.cos(a), np.sin(a)
    i, j = [(1, 2), (0, 2), (0, 1)][axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def _T(R, t):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def test_pnp_recovers_a_known_pose_with_outliers():
    rng = np.random.default_rng(0)
    n = 300
    pts = np.stack([rng.uniform(-2, 2, n), rng.uniform(-1, 1, n), rng.uniform(1.5, 5, n)], 1)  # reference frame
    T_cur_ref = _T(_rot(1, 0.08) @ _rot(0, -0.03), [0.12, -0.02, 0.2])
    pc = pts @ T_cur_ref[:3, :3].T + T_cur_ref[:3, 3]
    uv = CAM.project(pc) + rng.normal(0, 0.3, (n, 2))
    uv[:90] = rng.uniform([0, 0], [640, 480], (90, 2))  # 30 % outliers
    desc = rng.integers(0, 256, (n, 32), dtype=np.uint8)
    ref = Features(np.zeros((n, 2), np.float32), desc, pts)
    cur = Features(uv.astype(np.float32), desc.copy(), np.full((n, 3), np.nan))
    slam = RGBDSlam(CAM, SlamConfig())
    r = slam.pnp(cur, ref)
    assert r is not None and 190 <= r.inliers <= 215
    err = inverse(T_cur_ref) @ r.T_cam_ref
    assert np.linalg.norm(err[:3, 3]) < 5e-3
    assert np.degrees(np.arccos(np.clip((np.trace(err[:3, :3]) - 1) / 2, -1, 1))) < 0.1


def test_pose_graph_closes_a_synthetic_loop():
    # a square loop of 40 poses; odometry edges carry a yaw bias of 0.5 deg per step, one loop edge is exact
    n = 40
    true = []
    for k in range(n):
        a = 2 * np.pi * k / n
        true.append(_T(_rot(2, a + np.pi / 2), [4 * np.cos(a), 4 * np.sin(a), 0]))
    g = PoseGraph()
    drift = _rot(2, np.radians(0.5))
    est = true[0].copy()
    for k in range(n):
        g.add_node(k, est)
        if k + 1 < n:
            rel = inverse(true[k]) @ true[k + 1]
            rel_noisy = _T(rel[:3, :3] @ drift, rel[:3, 3])
            g.add_edge(k, k + 1, rel_noisy, 0.01, 0.01)
            est = est @ rel_noisy
    before = np.linalg.norm(g.poses[n - 1][:3, 3] - true[n - 1][:3, 3])
    g.add_edge(0, n - 1, inverse(true[0]) @ true[n - 1], 0.01, 0.01, robust=True)
    g.optimize()
    after = np.linalg.norm(g.poses[n - 1][:3, 3] - true[n - 1][:3, 3])
    mid = np.linalg.norm(g.poses[n // 2][:3, 3] - true[n // 2][:3, 3])
    assert before > 1.0 and after < 0.05 * before and mid < 0.5 * before


def test_place_recognition_finds_the_same_place():
    rng = np.random.default_rng(2)
    places = [rng.integers(0, 256, (300, 32), dtype=np.uint8) for _ in range(6)]
    voc = BinaryVocabulary(np.concatenate(places), 64)
    db = PlaceDatabase(voc)
    for k, d in enumerate(places):
        db.add(k, d)
    revisit = places[2].copy()
    flips = rng.random(revisit.shape) < 0.02
    revisit[flips] ^= 1  # a few bits differ
    db.add(10, revisit)
    best = db.query(10, max_key=5, top=1)
    assert best[0][0] == 2


def test_tracking_lost_is_reported_never_a_silent_jump():
    rng = np.random.default_rng(3)
    slam = RGBDSlam(intrinsics_for(320, 240), SlamConfig())
    tex = rng.integers(0, 256, (240, 320, 3), dtype=np.uint8)
    depth = np.full((240, 320), 2.0, np.float32)
    first = slam.track(tex, depth)
    assert first.status == "init"
    blank = slam.track(np.full((240, 320, 3), 128, np.uint8), depth)  # no features
    assert blank.status == "lost" and blank.T_world_cam is None
    idx, poses = slam.trajectory()
    assert idx.tolist() == [0] and slam.lost == 1
    no_depth = slam.track(tex, np.zeros((240, 320), np.float32))  # all-invalid depth: nothing to track against
    assert no_depth.status in ("lost", "ok", "relocalized")
    with pytest.raises(DataError, match="differ in size"):
        slam.track(tex, np.zeros((120, 160), np.float32))
    with pytest.raises(DataError, match="camera"):
        slam.track(np.zeros((120, 160, 3), np.uint8), np.zeros((120, 160), np.float32))


def test_tf_step_camera_to_base():
    T_bc = camera_mount(0.05, 0.3)
    base = _T(_rot(2, 0.7), [1.0, 2.0, 0.0])
    cam = base @ T_bc
    np.testing.assert_allclose(camera_to_base(cam, T_bc), base, atol=1e-12)
    np.testing.assert_allclose(planar(base), [1.0, 2.0, 0.7], atol=1e-12)
    # the optical axis (z) of the camera is the base's forward axis (x): ROS's x forward, y left, z up
    np.testing.assert_allclose(T_bc[:3, 2], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(T_bc[:3, 0], [0, -1, 0], atol=1e-12)


def _reference_search(uv, ref_desc, kps, desc, radius, max_dist=64, ratio=0.9):
    """The search by projection written with SciPy's k-d tree and numpy sorts (what the compiled kernel replaces)."""
    from itertools import chain

    from scipy.spatial import cKDTree

    pop = np.array([bin(i).count("1") for i in range(256)], dtype=np.uint8)
    lists = cKDTree(kps).query_ball_point(uv, radius)
    counts = np.fromiter(map(len, lists), int, len(lists))
    if counts.sum() == 0:
        return np.zeros(0, int), np.zeros(0, int)
    pi = np.repeat(np.arange(len(lists)), counts)
    ci = np.fromiter(chain.from_iterable(lists), int, counts.sum())
    d = pop[ref_desc[pi] ^ desc[ci]].sum(1).astype(np.int32)
    order = np.lexsort((d, pi))
    pi, ci, d = pi[order], ci[order], d[order]
    first = np.ones(len(pi), bool)
    first[1:] = pi[1:] != pi[:-1]
    second = np.full(len(pi), 10_000)
    nxt = np.nonzero(first)[0] + 1
    has2 = (nxt < len(pi)) & ~np.isin(nxt, np.nonzero(first)[0])
    second[np.nonzero(first)[0][has2]] = d[nxt[has2]]
    keep = first & (d < max_dist) & (d < ratio * second)
    pi, ci, d = pi[keep], ci[keep], d[keep]
    o = np.lexsort((d, ci))
    pi, ci = pi[o], ci[o]
    uniq = np.ones(len(ci), bool)
    uniq[1:] = ci[1:] != ci[:-1]
    return ci[uniq], pi[uniq]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_compiled_search_by_projection_equals_the_scipy_formulation(seed):
    from irobotics.mapping.matching import POPCOUNT, search_by_projection

    rng = np.random.default_rng(seed)
    n_kp, n_pt = 1200, 900
    kps = rng.uniform([0, 0], [640, 480], (n_kp, 2)).astype(np.float32)
    desc = rng.integers(0, 256, (n_kp, 32), dtype=np.uint8)
    src = rng.integers(0, n_kp, n_pt)  # projections near a keypoint, with its descriptor a few bits off
    uv = kps[src].astype(np.float64) + rng.normal(0, 4, (n_pt, 2))
    uv = np.clip(uv, 0, [639.9, 479.9])
    ref_desc = desc[src] ^ (rng.random((n_pt, 32)) < 0.05).astype(np.uint8) * rng.integers(1, 256, (n_pt, 32), dtype=np.uint8)
    ref_desc[: n_pt // 4] = rng.integers(0, 256, (n_pt // 4, 32), dtype=np.uint8)  # and some with no true match
    for radius in (8.0, 15.0, 45.0):
        ci, pi = search_by_projection(uv, ref_desc, kps, desc, radius, 64, 0.9, 640, 480, POPCOUNT)
        ci_ref, pi_ref = _reference_search(uv, ref_desc, kps, desc, radius)
        assert len(ci) > 100
        np.testing.assert_array_equal(ci, ci_ref)
        np.testing.assert_array_equal(pi, pi_ref)


def test_track_stream_with_the_feature_thread_equals_frame_by_frame():
    import cv2

    rng = np.random.default_rng(7)
    tex = cv2.GaussianBlur(rng.integers(0, 256, (520, 760), dtype=np.uint8), (0, 0), 1.5)
    tex = cv2.normalize(tex, None, 0, 255, cv2.NORM_MINMAX)
    depth = np.full((480, 640), 2.0, np.float32)
    frames = [(np.repeat(tex[20:500, 3 * k:3 * k + 640, None], 3, axis=2), depth) for k in range(12)]  # a wall passing by
    runs = {}
    for thread in (True, False):
        slam = RGBDSlam(CAM, SlamConfig(feature_thread=thread, loop_closure=False))
        statuses = [r.status for r in slam.track_stream(frames)]
        slam.finish()
        runs[thread] = (statuses, slam.trajectory())
    assert runs[True][0] == runs[False][0] and "lost" not in runs[True][0]
    np.testing.assert_array_equal(runs[True][1][0], runs[False][1][0])
    np.testing.assert_array_equal(runs[True][1][1], runs[False][1][1])
    assert abs(runs[True][1][1][-1][0, 3] - 33 * 2.0 / CAM.fx) < 0.01  # 33 px at 2 m: the camera moved along +x


def _base_tangent_pose(B0, T_bc, delta):
    """The camera pose whose base is B0 moved by ``delta`` (roll, pitch, yaw, x, y, z) in B0's frame."""
    import gtsam

    return (gtsam.Pose3(B0) * gtsam.Pose3.Expmap(np.asarray(delta, float))).matrix() @ T_bc


def test_planar_prior_penalizes_height_roll_and_pitch_of_the_base_only():
    import gtsam

    T_bc = camera_mount(0.05, 0.3, 0.1)
    g = PoseGraph()
    g.set_plane(T_bc, 0.0, 0.01, np.radians(0.5))
    B0 = _T(_rot(2, 0.9), [2.0, -1.0, 0.0])
    X0 = B0 @ T_bc
    np.testing.assert_allclose(g.planar_target(X0), X0, atol=1e-12)
    factor = gtsam.PriorFactorPose3(0, gtsam.Pose3(g.planar_target(X0)), g._plane_noise())

    def err(delta):
        v = gtsam.Values()
        v.insert(0, gtsam.Pose3(_base_tangent_pose(B0, T_bc, delta)))
        return factor.error(v)

    for i in (2, 3, 4):  # yaw, x, y of the base: free
        d = np.zeros(6)
        d[i] = 0.3
        assert err(d) < 1e-6
    for i, sigma in ((0, np.radians(0.5)), (1, np.radians(0.5)), (5, 0.01)):  # roll, pitch, height: 1 sigma = 0.5
        d = np.zeros(6)
        d[i] = sigma
        assert err(d) == pytest.approx(0.5, rel=1e-3)
    # the target of a tilted, lifted pose is its projection on the floor, same x, y and yaw
    X = _base_tangent_pose(B0, T_bc, [0.02, -0.03, 0.0, 0.0, 0.0, 0.2])
    Bt = g.planar_target(X) @ inverse(T_bc)
    np.testing.assert_allclose(Bt[:3, 2], [0, 0, 1], atol=1e-12)
    assert Bt[2, 3] == 0.0
    np.testing.assert_allclose(planar(Bt)[2], planar(X @ inverse(T_bc))[2], atol=1e-12)


def _chain(T_bc, n, pitch_bias_deg, yaw_bias_deg):
    """A planar tour of the base (0.2 m steps, turning), its camera-frame odometry with biased pitch and yaw."""
    true, est = [], []
    B = np.eye(4)
    for k in range(n):
        true.append(B @ T_bc)
        B = B @ _T(_rot(2, 0.05 if (k // 10) % 2 else -0.03), [0.2, 0.0, 0.0])
    g = PoseGraph()
    bias = _T(_rot(0, np.radians(pitch_bias_deg)) @ _rot(1, np.radians(yaw_bias_deg)), [0, 0, 0])  # optical x = pitch, y = yaw
    cur = true[0].copy()
    for k in range(n):
        g.add_node(k, cur)
        est.append(cur)
        if k + 1 < n:
            rel = inverse(true[k]) @ true[k + 1] @ bias
            g.add_edge(k, k + 1, rel, 0.01, 0.005)
            cur = cur @ rel
    return g, true


def test_planar_prior_removes_height_drift_and_leaves_the_planar_motion_alone():
    T_bc = camera_mount(0.05, 0.3, 0.0)
    g, true = _chain(T_bc, 60, 0.3, 0.0)  # pitch drift: the base climbs
    g.optimize()
    z_free = max(abs((T @ inverse(T_bc))[2, 3]) for T in g.poses.values())
    g2, _ = _chain(T_bc, 60, 0.3, 0.0)
    g2.set_plane(T_bc, 0.0, 0.01, np.radians(0.5))
    g2.optimize()
    bases = [T @ inverse(T_bc) for T in g2.poses.values()]
    assert z_free > 0.5
    assert max(abs(B[2, 3]) for B in bases) < 0.03
    assert max(np.degrees(np.arccos(np.clip(B[2, 2], -1, 1))) for B in bases) < 1.0
    truth = [T @ inverse(T_bc) for T in true]
    xy_err = max(np.linalg.norm(B[:2, 3] - Bt[:2, 3]) for B, Bt in zip(bases, truth))
    assert xy_err < 0.05  # the x-y path stays the planar odometry's (here exact in x-y)
    # a planar chain with yaw drift: the prior changes nothing (x, y and yaw are free)
    g3, _ = _chain(T_bc, 60, 0.0, 0.4)
    g3.optimize()
    g4, _ = _chain(T_bc, 60, 0.0, 0.4)
    g4.set_plane(T_bc, 0.0, 0.01, np.radians(0.5))
    g4.optimize()
    for k in g3.poses:
        np.testing.assert_allclose(g4.poses[k], g3.poses[k], atol=1e-6)


def test_planar_prior_needs_the_camera_mounting():
    with pytest.raises(ValueError, match="planar_sigma_z"):
        RGBDSlam(CAM, SlamConfig(planar_sigma_z=0.01))
    with pytest.raises(Exception, match="planar_sigma_z"):
        SlamConfig(planar_sigma_z=-1.0)
