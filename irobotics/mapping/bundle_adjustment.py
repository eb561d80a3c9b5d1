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
        fx, b = self.cam.fx, self.baseline
        meas = []  # (keyframe, point, StereoPoint2)
        init = gtsam.Values()
        j = 0
        for members in tracks.values():
            valid = [(k, i) for k, i in members if np.isfinite(obs[k].z[i]) and obs[k].z[i] > 0]
            if len({k for k, _ in valid}) < 2:
                continue
            pts = []
            for k, i in valid:
                z = float(obs[k].z[i])
                u, v = (float(c) for c in obs[k].uv[i])
                pc = np.array([(u - self.cam.cx) * z / self.cam.fx, (v - self.cam.cy) * z / self.cam.fy, z])
                pts.append(poses[k][:3, :3] @ pc + poses[k][:3, 3])
                meas.append((k, j, gtsam.StereoPoint2(u, u - fx * b / z, v)))
            init.insert(L(j), gtsam.Point3(*np.median(np.array(pts), axis=0)))
            j += 1
        used = {k for k, _, _ in meas}
        free = used - fixed
        if j == 0 or not free:
            return {k: T.copy() for k, T in poses.items()}
        for k in used:
            init.insert(X(k), gtsam.Pose3(poses[k]))
        anchors = (used & fixed) or {min(used)}  # no anchor in the window: hold the oldest
        free -= anchors
        result = self._solve(meas, anchors, init, self.iterations // 2 + 1)
        if result is None:
            return {k: T.copy() for k, T in poses.items()}
        # ORB-SLAM2's second pass: observations beyond the Huber threshold are left out, then optimize again
        keep = []
        for k, jj, m in meas:
            try:
                p = gtsam.StereoCamera(result.atPose3(X(k)), self.K).project(result.atPoint3(L(jj)))
            except RuntimeError:  # behind the camera
                continue
            r = np.array([p.uL() - m.uL(), p.uR() - m.uR(), p.v() - m.v()]) / self.sigma_px
            if r @ r < self.huber ** 2:
                keep.append((k, jj, m))
        seen: dict = {}
        for k, jj, _ in keep:
            seen.setdefault(jj, set()).add(k)
        keep = [x for x in keep if len(seen[x[1]]) >= 2]
        if {k for k, _, _ in keep} >= free | anchors:
            init2 = gtsam.Values()
            for k in {k for k, _, _ in keep}:
                init2.insert(X(k), result.atPose3(X(k)))
            for jj in {jj for _, jj, _ in keep}:
                init2.insert(L(jj), result.atPoint3(L(jj)))
            second = self._solve(keep, anchors, init2, self.iterations)
            result = result if second is None else second
        out = {k: T.copy() for k, T in poses.items()}
        for k in free:
            T = result.atPose3(X(k)).matrix()
            if np.isfinite(T).all():
                out[k] = T
        return out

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
