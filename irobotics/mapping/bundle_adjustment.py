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

from irobotics.robots.diff_drive.camera import CameraIntrinsics


@dataclass
class Observation:
    uv: np.ndarray  # (N, 2) pixel coordinates of the keyframe's features
    z: np.ndarray  # (N,) depth (m) per feature, NaN without one


def X(k: int) -> int:
    return gtsam.symbol("x", k)


def L(j: int) -> int:
    return gtsam.symbol("l", j)


def _find(parent: dict, x):
    root = x
    while parent.setdefault(root, root) != root:
        root = parent[root]
    while parent[x] != root:
        parent[x], x = root, parent[x]
    return root


class LocalBundleAdjuster:
    """Bundle adjustment of a window of keyframes over the map points they share.

    ``baseline`` (m): the virtual stereo baseline of the RGB-D measurement; ``sigma_px``: the pixel noise of
    (u_L, u_R, v); ``huber``: the Huber threshold in sigmas (ORB-SLAM2: sqrt(7.815), the 95 % chi-square bound of
    three degrees of freedom)."""

    def __init__(self, cam: CameraIntrinsics, baseline: float = 0.08, sigma_px: float = 1.0, huber: float = 2.8,
                 iterations: int = 10):
        self.cam = cam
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
        parent: dict = {}
        kfs_of: dict = {}  # root -> keyframes in its track: a merge that would see one point twice in a keyframe is refused
        for a, b, ia, ib in matches:
            if a not in poses or b not in poses:
                continue
            for x, y in zip(ia.tolist(), ib.tolist()):
                ra, rb = _find(parent, (a, x)), _find(parent, (b, y))
                if ra == rb:
                    continue
                ka, kb = kfs_of.get(ra, {ra[0]}), kfs_of.get(rb, {rb[0]})
                if ka & kb:
                    continue
                parent[ra] = rb
                kfs_of[rb] = ka | kb
                kfs_of.pop(ra, None)
        tracks: dict = {}
        for node in list(parent):
            tracks.setdefault(_find(parent, node), []).append(node)
        return self._optimize_tracks(poses, obs, list(tracks.values()), fixed)

    def _optimize_tracks(self, poses, obs, tracks, fixed):
        cam, fx, b = self.cam, self.cam.fx, self.baseline
        ks, iis, js = [], [], []
        for t, members in enumerate(tracks):
            for k, i in members:
                ks.append(k)
                iis.append(i)
                js.append(t)
        if not ks:
            return {k: T.copy() for k, T in poses.items()}
        ks, iis, js = np.array(ks), np.array(iis), np.array(js)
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
        n_obs = np.bincount(js, minlength=len(tracks))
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
        meas = [(int(k), int(j), gtsam.StereoPoint2(float(u), float(u - fx * b / zz), float(v)))
                for k, j, (u, v), zz in zip(ks, js, uv, z)]
        init = gtsam.Values()
        for j in range(n_pts):
            init.insert(L(j), gtsam.Point3(*med[j]))
        used = {int(k) for k in np.unique(ks)}
        free = used - fixed
        if not free:
            return {k: T.copy() for k, T in poses.items()}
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
