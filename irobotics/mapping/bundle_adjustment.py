"""Local bundle adjustment of the recent keyframes and their map points (ORB-SLAM2's local BA, Mur-Artal and
Tardos 2017, Section V-C; Alban et al., Section III-B: the RGB-D form of eq. 1 with eq. 3's stereo
coordinate), with GTSAM.

Each keyframe feature with a depth gives a "virtual stereo" measurement (u_L, u_R, v) with
u_R = u_L - f_x b / z (ORB-SLAM2's treatment of RGB-D: a baseline ``b`` turns depth into a disparity). Features
matched between keyframes (the PnP inliers of the tracking, covisibility and loop checks) are joined into map
points by union-find. Levenberg-Marquardt then minimizes the sum of Huber-robust reprojection errors of
:class:`gtsam.GenericStereoFactor3D` over the free keyframe poses T_world_cam and the points; the oldest
keyframes of the window are held fixed (gauge) as in ORB-SLAM2, whose local BA fixes the keyframes that see
the local points without being in the window.
"""

from __future__ import annotations

from dataclasses import dataclass

import gtsam
import numpy as np

from irobotics.mapping.schur_lm import StereoBAProblem, union_tracks
from irobotics.robots.diff_drive.camera import CameraIntrinsics


@dataclass
class Observation:
    uv: np.ndarray  # (N, 2) pixel coordinates of the keyframe's features
    z: np.ndarray  # (N,) depth (m) per feature, NaN without one


def X(k: int) -> int:
    return gtsam.symbol("x", k)


def L(j: int) -> int:
    return gtsam.symbol("l", j)


class LocalBundleAdjuster:
    """Bundle adjustment of a window of keyframes over the map points they share.

    ``baseline`` (m): the virtual stereo baseline of the RGB-D measurement; ``sigma_px``: the pixel noise of
    (u_L, u_R, v); ``huber``: the Huber threshold in sigmas (ORB-SLAM2: sqrt(7.815), the 95 % chi-square bound of
    three degrees of freedom)."""

    def __init__(self, cam: CameraIntrinsics, baseline: float = 0.08, sigma_px: float = 1.0, huber: float = 2.8,
                 iterations: int = 10, solver: str = "schur"):
        if solver not in ("schur", "gtsam"):
            raise ValueError(f"env.slam.ba_solver: expected 'schur' or 'gtsam', got {solver!r}")
        self.cam, self.solver = cam, solver
        self.baseline, self.iterations = baseline, iterations
        self.sigma_px, self.huber = sigma_px, huber
        self.K = gtsam.Cal3_S2Stereo(cam.fx, cam.fy, 0.0, cam.cx, cam.cy, baseline)
        self.noise = gtsam.noiseModel.Robust.Create(gtsam.noiseModel.mEstimator.Huber.Create(huber),
                                                    gtsam.noiseModel.Isotropic.Sigma(3, sigma_px))

    def optimize(self, poses: dict[int, np.ndarray], obs: dict[int, Observation],
                 matches: list[tuple[int, int, np.ndarray, np.ndarray]], fixed: set[int]) -> dict[int, np.ndarray]:
        """Refined T_world_cam of the keyframes in ``poses`` (``fixed`` ones unchanged).

        ``matches``: (keyframe a, keyframe b, feature indices in a, feature indices in b) of matched features,
        both with depth. Returns the input poses when too little is shared to constrain them."""
        used = [(a, b, np.asarray(ia, np.int64), np.asarray(ib, np.int64)) for a, b, ia, ib in matches
                if a in poses and b in poses and len(ia)]
        if not used:
            return {k: T.copy() for k, T in poses.items()}
        kf_list = sorted({m[0] for m in used} | {m[1] for m in used})
        slot = {k: i for i, k in enumerate(kf_list)}
        span = 1 + max(int(max(ia.max(), ib.max())) for _, _, ia, ib in used)
        # the matched features as nodes, numbered in order of first appearance (a's feature, then b's, pair by pair)
        keys = np.concatenate([np.stack([slot[a] * span + ia, slot[b] * span + ib], 1).ravel() for a, b, ia, ib in used])
        uniq, first, inv = np.unique(keys, return_index=True, return_inverse=True)
        rank = np.empty(len(uniq), np.int64)
        rank[np.argsort(first, kind="stable")] = np.arange(len(uniq))
        node = rank[inv]  # node id of each entry of keys
        node_key = np.empty(len(uniq), np.int64)
        node_key[rank] = uniq
        roots = union_tracks(node[0::2], node[1::2], node_key // span, len(kf_list))
        # tracks in order of their first node, members in node order (a track holds a keyframe at most once)
        _, track_first, track = np.unique(roots, return_index=True, return_inverse=True)
        order = np.empty(len(track_first), np.int64)
        order[np.argsort(track_first, kind="stable")] = np.arange(len(track_first))
        track = order[track]
        by_track = np.argsort(track, kind="stable")
        ks = np.asarray(kf_list, np.int64)[node_key[by_track] // span]
        return self._optimize_tracks(poses, obs, ks, node_key[by_track] % span, track[by_track], fixed)

    def _optimize_tracks(self, poses, obs, ks, iis, js, fixed):
        """``ks``, ``iis``, ``js``: keyframe, feature index and track of each member of a track."""
        cam, fx, b = self.cam, self.cam.fx, self.baseline
        n_tracks = int(js.max()) + 1
        z = np.empty(len(ks))
        uv = np.empty((len(ks), 2))
        pw = np.empty((len(ks), 3))
        for k in np.unique(ks):  # per keyframe: its features' depth and world points
            m = ks == k
            z[m] = obs[k].z[iis[m]]
            uv[m] = obs[k].uv[iis[m]]
        valid = np.isfinite(z) & (z > 0)
        ks, iis, js, z, uv, pw = ks[valid], iis[valid], js[valid], z[valid], uv[valid], pw[valid]
        for k in np.unique(ks):
            m = ks == k
            pc = np.stack([(uv[m, 0] - cam.cx) * z[m] / cam.fx, (uv[m, 1] - cam.cy) * z[m] / cam.fy, z[m]], 1)
            pw[m] = pc @ poses[k][:3, :3].T + poses[k][:3, 3]
        # tracks seen by fewer than two keyframes are left out (a track holds a keyframe at most once)
        n_obs = np.bincount(js, minlength=n_tracks)
        keep = n_obs[js] >= 2
        ks, js, z, uv, pw = ks[keep], js[keep], z[keep], uv[keep], pw[keep]
        if len(ks) == 0:
            return {k: T.copy() for k, T in poses.items()}
        _, js = np.unique(js, return_inverse=True)  # points numbered 0..n-1 in order of their tracks
        n_pts = int(js.max()) + 1
        # each point starts at the median of its observations (per coordinate)
        counts = np.bincount(js, minlength=n_pts)
        start = np.r_[0, np.cumsum(counts)[:-1]]
        med = np.empty((n_pts, 3))
        for c in range(3):
            o = np.lexsort((pw[:, c], js))
            v = pw[o, c]
            lo, hi = start + (counts - 1) // 2, start + counts // 2
            med[:, c] = 0.5 * (v[lo] + v[hi])
        used = {int(k) for k in np.unique(ks)}
        free = used - fixed
        if not free:
            return {k: T.copy() for k, T in poses.items()}
        if self.solver == "schur":
            return self._optimize_schur(poses, ks, js, uv, z, med, used, fixed)
        meas = [(int(k), int(j), gtsam.StereoPoint2(float(u), float(u - fx * b / zz), float(v)))
                for k, j, (u, v), zz in zip(ks, js, uv, z)]
        init = gtsam.Values()
        for j in range(n_pts):
            init.insert(L(j), gtsam.Point3(*med[j]))
        for k in used:
            init.insert(X(k), gtsam.Pose3(poses[k]))
        anchors = (used & fixed) or {min(used)}  # no anchor in the window: hold the oldest
        free -= anchors
        result = self._solve(meas, anchors, init, self.iterations // 2 + 1)
        if result is None:
            return {k: T.copy() for k, T in poses.items()}
        # ORB-SLAM2's second pass: observations beyond the Huber threshold are left out, then optimize again
        r2 = self._residuals(result, ks, js, uv, z, n_pts)
        ok = r2 < self.huber ** 2
        seen = np.bincount(js[ok], minlength=n_pts)
        ok &= seen[js] >= 2
        keep_meas = [m for m, o in zip(meas, ok) if o]
        if {m[0] for m in keep_meas} >= free | anchors:
            init2 = gtsam.Values()
            for k in {m[0] for m in keep_meas}:
                init2.insert(X(k), result.atPose3(X(k)))
            for jj in np.unique(js[ok]):
                init2.insert(L(int(jj)), result.atPoint3(L(int(jj))))
            second = self._solve(keep_meas, anchors, init2, self.iterations)
            result = result if second is None else second
        out = {k: T.copy() for k, T in poses.items()}
        for k in free:
            T = result.atPose3(X(k)).matrix()
            if np.isfinite(T).all():
                out[k] = T
        return out

    def _optimize_schur(self, poses, ks, js, uv, z, med, used, fixed):
        """The same two passes as the GTSAM path with :class:`.schur_lm.StereoBAProblem`'s solver."""
        anchors = (used & fixed) or {min(used)}
        free = sorted(used - anchors)
        order = free + sorted(anchors)
        slot = {k: i for i, k in enumerate(order)}
        ci = np.array([slot[int(k)] for k in ks])
        meas = np.stack([uv[:, 0], uv[:, 0] - self.cam.fx * self.baseline / z, uv[:, 1]], 1)
        R = np.array([poses[k][:3, :3] for k in order], float)
        t = np.array([poses[k][:3, 3] for k in order], float)
        cam = self.cam

        def problem(m, pts):
            ids, pj = np.unique(pts, return_inverse=True)
            return StereoBAProblem(cam.fx, cam.fy, cam.cx, cam.cy, self.baseline, self.sigma_px, self.huber,
                                   ci[m], pj, meas[m], len(free), len(ids)), ids

        everything = np.ones(len(ci), bool)
        prob, ids = problem(everything, js)
        try:
            R, t, P = prob.solve(R, t, med[ids], self.iterations // 2 + 1)
        except FloatingPointError:
            return {k: T.copy() for k, T in poses.items()}
        # ORB-SLAM2's second pass: observations beyond the Huber threshold are left out, then optimize again
        ok = prob.squared_errors(R, t, P) < self.huber ** 2
        seen = np.bincount(js[ok], minlength=len(med))
        ok &= seen[js] >= 2
        if set(ci[ok].tolist()) >= set(range(len(order))):
            prob2, ids2 = problem(ok, js[ok])
            try:
                R, t, _ = prob2.solve(R, t, P[ids2], self.iterations)
            except FloatingPointError:
                pass
        out = {k: T.copy() for k, T in poses.items()}
        for i, k in enumerate(free):
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = R[i], t[i]
            if np.isfinite(T).all():
                out[k] = T
        return out

    def _residuals(self, result, ks, js, uv, z, n_pts) -> np.ndarray:
        """Squared whitened stereo reprojection errors of the observations (inf behind the camera)."""
        cam, fx, b = self.cam, self.cam.fx, self.baseline
        P = np.array([result.atPoint3(L(j)) for j in range(n_pts)]).reshape(-1, 3)
        r2 = np.full(len(ks), np.inf)
        for k in np.unique(ks):
            m = ks == k
            T = result.atPose3(X(int(k))).matrix()
            pc = (P[js[m]] - T[:3, 3]) @ T[:3, :3]  # world -> camera
            zc = pc[:, 2]
            front = zc > 0
            zc = np.where(front, zc, 1.0)
            u = cam.fx * pc[:, 0] / zc + cam.cx
            v = cam.fy * pc[:, 1] / zc + cam.cy
            du = u - uv[m, 0]
            dur = (u - fx * b / zc) - (uv[m, 0] - fx * b / z[m])
            dv = v - uv[m, 1]
            e = (du ** 2 + dur ** 2 + dv ** 2) / self.sigma_px ** 2
            r2[m] = np.where(front, e, np.inf)
        return r2

    def _solve(self, meas, anchors: set[int], init: gtsam.Values, iterations: int):
        graph = gtsam.NonlinearFactorGraph()
        for k, j, m in meas:
            graph.add(gtsam.GenericStereoFactor3D(m, self.noise, X(k), L(j), self.K))
        for k in anchors:
            graph.add(gtsam.NonlinearEqualityPose3(X(k), init.atPose3(X(k))))
        params = gtsam.LevenbergMarquardtParams()
        params.setMaxIterations(iterations)
        try:
            return gtsam.LevenbergMarquardtOptimizer(graph, init, params).optimize()
        except RuntimeError:  # an indeterminate system (a point seen too little): keep the poses
            return None


_ADJUSTERS: dict = {}


def run_local_ba(params: tuple, poses, obs, matches, fixed) -> dict[int, np.ndarray]:
    """:meth:`LocalBundleAdjuster.optimize` with the adjuster of ``params`` (cam, baseline, sigma_px, huber,
    iterations), kept per process: what :class:`irobotics.mapping.frontend.RGBDSlam`'s worker process runs."""
    ba = _ADJUSTERS.get(params)
    if ba is None:
        ba = _ADJUSTERS[params] = LocalBundleAdjuster(*params)
    return ba.optimize(poses, obs, matches, fixed)
