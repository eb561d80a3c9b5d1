"""Local bundle adjustment (irobotics.mapping.bundle_adjustment) on synthetic keyframes with a known answer."""

import numpy as np

from irobotics.mapping.bundle_adjustment import LocalBundleAdjuster, Observation
from irobotics.mapping.tf import inverse
from irobotics.robots.diff_drive.camera import intrinsics_for


def _rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _scene(rng, n_kf=6, n_pts=300):
    cam = intrinsics_for(320, 240)
    poses = {}
    for k in range(n_kf):  # a camera moving sideways and turning a little, looking at a wall of points
        T = np.eye(4)
        T[:3, :3] = _rot_y(0.03 * k)
        T[:3, 3] = [0.15 * k, 0.0, 0.02 * k]
        poses[k] = T
    pts = np.stack([rng.uniform(-1.5, 2.5, n_pts), rng.uniform(-1.0, 1.0, n_pts), rng.uniform(2.0, 4.0, n_pts)], 1)
    obs, vis = {}, {}
    for k, T in poses.items():
        pc = (pts - T[:3, 3]) @ T[:3, :3]  # world -> camera: R^T (p - t)
        uv = cam.project(pc) + rng.normal(0, 0.3, (n_pts, 2))
        z = pc[:, 2] * (1 + rng.normal(0, 0.003, n_pts))
        ok = (pc[:, 2] > 0.1) & (uv[:, 0] >= 0) & (uv[:, 0] < 320) & (uv[:, 1] >= 0) & (uv[:, 1] < 240)
        z[~ok] = np.nan
        obs[k], vis[k] = Observation(uv, z), ok
    matches = []
    for a in poses:  # every point seen in both keyframes, a few wrong matches among them
        for b in range(a + 1, min(a + 3, n_kf)):
            both = np.nonzero(vis[a] & vis[b])[0]
            ib = both.copy()
            wrong = rng.choice(len(both), len(both) // 20, replace=False)
            ib[wrong] = rng.permutation(ib[wrong])
            matches.append((a, b, both, ib))
    return cam, poses, obs, matches


def _perturb(T, rng, t=0.03, r=0.01):
    d = np.eye(4)
    w = rng.normal(0, r, 3)
    th = np.linalg.norm(w)
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) / max(th, 1e-12)
    d[:3, :3] = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
    d[:3, 3] = rng.normal(0, t, 3)
    return T @ d


def _err(est, gt):
    return float(np.sqrt(np.mean([np.sum((inverse(gt[k]) @ est[k])[:3, 3] ** 2) for k in gt])))


def test_local_ba_reduces_pose_error_and_keeps_fixed_keyframes():
    rng = np.random.default_rng(3)
    cam, gt, obs, matches = _scene(rng)
    noisy = {k: (T.copy() if k < 2 else _perturb(T, rng)) for k, T in gt.items()}
    out = LocalBundleAdjuster(cam).optimize(noisy, obs, matches, fixed={0, 1})
    before, after = _err(noisy, gt), _err(out, gt)
    assert before > 0.02
    assert after < 0.2 * before, (before, after)
    assert after < 0.005
    for k in (0, 1):
        np.testing.assert_array_equal(out[k], noisy[k])


def test_local_ba_without_shared_points_keeps_the_poses():
    rng = np.random.default_rng(4)
    cam, gt, obs, _ = _scene(rng, n_kf=3)
    out = LocalBundleAdjuster(cam).optimize(gt, obs, [], fixed={0})
    for k in gt:
        np.testing.assert_array_equal(out[k], gt[k])


def test_the_worker_process_gives_the_inline_result():
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    from irobotics.mapping.bundle_adjustment import run_local_ba

    rng = np.random.default_rng(5)
    cam, gt, obs, matches = _scene(rng, n_kf=4, n_pts=150)
    noisy = {k: (T.copy() if k == 0 else _perturb(T, rng)) for k, T in gt.items()}
    params = (cam, 2.0, 1.0, 2.8, 6)
    inline = LocalBundleAdjuster(*params).optimize(noisy, obs, matches, {0})
    with ProcessPoolExecutor(1, mp_context=mp.get_context("spawn")) as pool:
        remote = pool.submit(run_local_ba, params, noisy, obs, matches, {0}).result()
    for k in gt:
        np.testing.assert_array_equal(remote[k], inline[k])



def test_schur_lm_reaches_gtsams_minimum():
    """The compiled Schur-complement LM (irobotics.mapping.schur_lm) against GTSAM's LM on the same problems, with
    wrong matches among the observations (the Huber cost and the second pass both act)."""
    for seed in (3, 8):
        rng = np.random.default_rng(seed)
        cam, gt, obs, matches = _scene(rng, n_kf=7, n_pts=500)
        noisy = {k: (T.copy() if k < 2 else _perturb(T, rng)) for k, T in gt.items()}
        for iters in (6, 20):
            a = LocalBundleAdjuster(cam, 2.0, 1.0, 2.8, iters, solver="schur").optimize(noisy, obs, matches, {0, 1})
            b = LocalBundleAdjuster(cam, 2.0, 1.0, 2.8, iters, solver="gtsam").optimize(noisy, obs, matches, {0, 1})
            assert _err(a, gt) < 0.2 * _err(noisy, gt)
            for k in gt:
                np.testing.assert_allclose(a[k], b[k], atol=1e-7)


def test_tracks_refuse_a_join_that_sees_a_point_twice_in_one_keyframe():
    from irobotics.mapping.schur_lm import union_tracks

    # nodes: 0 = (kf 0, f0), 1 = (kf 1, f0), 2 = (kf 2, f0), 3 = (kf 0, f1); matches 0-1, 1-2, then 2-3 would put
    # two features of keyframe 0 into one track
    roots = union_tracks(np.array([0, 1, 2]), np.array([1, 2, 3]), np.array([0, 1, 2, 0]), 3)
    assert roots[0] == roots[1] == roots[2] != roots[3]
    # more than 64 keyframes: the keyframe sets span several words
    n = 130
    roots = union_tracks(np.arange(n - 1), np.arange(1, n), np.arange(n), n)
    assert len(set(roots.tolist())) == 1


def test_bad_solver_name_is_refused():
    import pytest

    from irobotics.errors import ConfigError
    from irobotics.mapping.config import SlamConfig

    with pytest.raises(ValueError, match="ba_solver"):
        LocalBundleAdjuster(intrinsics_for(320, 240), solver="ceres")
    with pytest.raises(ConfigError, match="env.slam.ba_solver"):
        SlamConfig(ba_solver="ceres")
