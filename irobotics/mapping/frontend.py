"""RGB-D visual SLAM from kept parts, in the role of ORB-SLAM2 (Mur-Artal and Tardos 2017; Alban et al.,
Section III-B, eqs. 1-3): ORB features (OpenCV), frame-to-keyframe tracking by PnP RANSAC, keyframes,
relocalization, loop detection (:mod:`.place_recognition` + a geometric check) and pose-graph optimization
(:mod:`.pose_graph`).

Tracking. Every frame's ORB keypoints (spread over an 8 x 6 grid) take the depth under them (kept within
[depth_min, depth_max]; eq. 3's stereo coordinate is what an RGB-D camera provides this way). As in ORB-SLAM2,
the current keyframe's 3-D points are projected with the constant-velocity prediction of the pose and matched
to the keypoints near their projection (search by projection), and the pose is refined from the prediction by
Levenberg-Marquardt on the reprojection error of the inliers (motion-only BA, eq. 1 with eq. 2's projection; a
shrinking inlier gate stands in for the Huber cost). Without a prediction or when that fails, the descriptors
are matched brute force (Hamming, Lowe's ratio test) and the pose comes from PnP in RANSAC (OpenCV's AP3P
minimal solver), refined the same way. A new keyframe is made when the inliers drop under
``kf_min_inliers`` or under ``kf_inlier_ratio`` of those of the first frame tracked against the keyframe, or
the camera moved ``kf_translation`` m / turned ``kf_rotation_deg`` since the keyframe;
it is linked in the pose graph to the keyframe it was tracked from and, by guided matching, to the
``covisibility_links`` keyframes before it.

Local bundle adjustment (ORB-SLAM2's local mapping). At each new keyframe, the ``ba_window`` latest keyframes
and the map points they share (their PnP inlier matches joined into tracks) are refined by
:class:`.bundle_adjustment.LocalBundleAdjuster` with the ``ba_fixed`` keyframes before them held fixed; the
keyframe-to-keyframe edges among them take the refined relative poses. The adjustment of keyframe k is applied
when keyframe k + 1 is made (or at :meth:`RGBDSlam.finish`): it can run in a worker process beside the tracking
(``ba_worker``; GTSAM holds Python's GIL, so a thread would not run beside it) and the results are the same
whether it runs there or inline, never dependent on timing.

Global bundle adjustment. After a run with loop closures, :meth:`RGBDSlam.finish` refines every keyframe and
map point (tracking, covisibility and loop matches) from the pose graph's solution (ORB-SLAM2's full BA after a
loop closure; ``global_ba``).

Lost tracking (fewer than ``min_inliers`` inliers, or fewer features than that): the frame is matched against
the latest keyframes and the best place-recognition candidates; with enough inliers tracking resumes from that
keyframe (relocalized), else the frame is reported lost (:attr:`TrackResult.status` = ``"lost"``, no pose:
never a silent jump).

Loop closure. Every new keyframe queries the keyframe database; a candidate at least ``loop_min_gap``
keyframes older that passes the geometric check (PnP RANSAC with ``loop_min_inliers`` inliers) adds a robust
loop edge (up to ``loop_max_edges`` per keyframe), and the pose graph is optimized. Frame poses are kept relative to their keyframe, so every frame
follows its keyframe's correction (:meth:`RGBDSlam.trajectory`).

Planar prior (``planar_sigma_z`` > 0, with the camera's mounting ``T_base_cam``): for a robot on a flat floor, the
pose graph holds every keyframe's base to the first keyframe's height with no roll or pitch
(:meth:`.pose_graph.PoseGraph.set_plane`); x, y and yaw stay free. Off by default (a hand-held camera).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import cv2
import numpy as np

from irobotics.errors import DataError
from irobotics.mapping.bundle_adjustment import LocalBundleAdjuster, Observation, run_local_ba
from irobotics.mapping.config import SlamConfig
from irobotics.mapping.matching import POPCOUNT, search_by_projection
from irobotics.mapping.place_recognition import BinaryVocabulary, PlaceDatabase
from irobotics.mapping.pose_graph import PoseGraph
from irobotics.mapping.tf import inverse
from irobotics.robots.diff_drive.camera import CameraIntrinsics

log = logging.getLogger(__name__)


@dataclass
class Features:
    kps: np.ndarray  # (N, 2) float32 pixel coordinates
    desc: np.ndarray  # (N, 32) uint8
    pts: np.ndarray  # (N, 3) optical-frame points (NaN without a valid depth)

    @property
    def has_depth(self) -> np.ndarray:
        return np.isfinite(self.pts[:, 2])


@dataclass
class Keyframe:
    key: int
    frame: int
    feats: Features
    T_world: np.ndarray


@dataclass
class TrackResult:
    status: str  # ok | new_keyframe | relocalized | lost | init
    T_world_cam: np.ndarray | None
    inliers: int
    keyframe: int | None
    loop: tuple[int, int] | None = None


@dataclass
class PnPResult:
    T_cam_ref: np.ndarray  # maps the reference's frame into the camera's
    inliers: int
    inlier_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    ref_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, int))  # the inliers' features in the reference


class RGBDSlam:
    def __init__(self, cam: CameraIntrinsics, cfg: SlamConfig = SlamConfig(), T_world_cam0: np.ndarray | None = None,
                 T_base_cam: np.ndarray | None = None):
        if cfg.planar_sigma_z > 0 and T_base_cam is None:
            raise ValueError("env.slam.planar_sigma_z: the planar prior needs the camera's mounting T_base_cam")
        self.cam, self.cfg = cam, cfg
        self.T_base_cam = None if T_base_cam is None else np.asarray(T_base_cam, dtype=float)
        self.K = cam.matrix()
        self.orb = cv2.ORB_create(nfeatures=2 * cfg.n_features, scaleFactor=cfg.scale_factor, nlevels=cfg.n_levels,
                                  fastThreshold=cfg.fast_threshold)
        self.matcher = cv2.BFMatcher(cv2.NORM_HAMMING)
        self.reproj = cfg.pnp_reproj_px * cam.width / 640.0
        self.T0 = np.eye(4) if T_world_cam0 is None else np.asarray(T_world_cam0, dtype=float)
        self.keyframes: dict[int, Keyframe] = {}
        self.graph = PoseGraph()
        self.frames: list[tuple[int, np.ndarray] | None] = []  # per frame: (keyframe, T_kf_cam) or None (lost)
        self.ref: int | None = None
        self.last_T: np.ndarray | None = None  # last tracked camera pose and the motion since the frame before
        self.velocity = np.eye(4)
        self.ref_inliers: int | None = None  # inliers of the first frame tracked against the current keyframe
        self.voc: BinaryVocabulary | None = None
        self.db: PlaceDatabase | None = None
        self.loops: list[tuple[int, int, int]] = []  # (keyframe, matched older keyframe, inliers)
        self.lost = 0
        self.relocalized = 0
        self.last_features: Features | None = None
        self.kf_matches: list[tuple[int, int, np.ndarray, np.ndarray]] = []  # (kf a, kf b, features in a, in b)
        self.loop_matches: list[tuple[int, int, np.ndarray, np.ndarray]] = []  # the same, of the loop closures
        self.ba_params = (cam, cfg.ba_baseline, cfg.ba_sigma_px * cam.width / 640.0, 2.8, cfg.ba_iterations, cfg.ba_solver)
        self.ba = LocalBundleAdjuster(*self.ba_params) if cfg.ba_window > 0 else None
        self._ba_pending = None  # (keys, fixed, result or future) of the local BA not yet applied
        self._ba_pool = None  # the worker process (env.slam.ba_worker)

    # -- features ---------------------------------------------------------------------------------
    def features(self, rgb: np.ndarray, depth: np.ndarray) -> Features:
        rgb, depth = np.asarray(rgb), np.asarray(depth)
        if rgb.ndim != 3 or rgb.shape[2] != 3:
            raise DataError(f"rgb: expected an (H, W, 3) image, got shape {rgb.shape}")
        if depth.shape != rgb.shape[:2]:
            raise DataError(f"depth {depth.shape} and rgb {rgb.shape[:2]} differ in size")
        if rgb.shape[:2] != (self.cam.height, self.cam.width):
            raise DataError(f"rgb: {rgb.shape[1]}x{rgb.shape[0]} does not match the camera's {self.cam.width}x{self.cam.height}")
        gray = cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.uint8), cv2.COLOR_RGB2GRAY)
        kps = self._spread(self.orb.detect(gray, None))
        kps, desc = self.orb.compute(gray, kps)
        if desc is None or not kps:
            return Features(np.zeros((0, 2), np.float32), np.zeros((0, 32), np.uint8), np.zeros((0, 3)))
        uv = np.array([k.pt for k in kps], dtype=np.float32)
        ui = np.clip(np.round(uv[:, 0]).astype(int), 0, self.cam.width - 1)
        vi = np.clip(np.round(uv[:, 1]).astype(int), 0, self.cam.height - 1)
        z = depth[vi, ui].astype(np.float64)
        ok = np.isfinite(z) & (z >= self.cfg.depth_min) & (z <= self.cfg.depth_max)
        pts = np.full((len(uv), 3), np.nan)
        pts[ok] = np.stack([(uv[ok, 0] - self.cam.cx) * z[ok] / self.cam.fx, (uv[ok, 1] - self.cam.cy) * z[ok] / self.cam.fy, z[ok]], 1)
        return Features(uv, desc, pts)

    def _spread(self, kps) -> list:
        """Keep the strongest keypoints per cell of an 8 x 6 grid, up to ``n_features`` in all (ORB-SLAM2
        distributes its features over the image the same way, with a quadtree)."""
        if len(kps) <= self.cfg.n_features:
            return list(kps)
        gx, gy = 8, 6
        per = int(np.ceil(self.cfg.n_features / (gx * gy)))
        resp = np.fromiter((k.response for k in kps), np.float64, len(kps))
        uv = cv2.KeyPoint_convert(kps)
        order = np.argsort(-resp, kind="stable")  # strongest first
        cell = ((uv[order, 0] * gx / self.cam.width).astype(np.int64) * gy + (uv[order, 1] * gy / self.cam.height).astype(np.int64))
        by_cell = np.argsort(cell, kind="stable")  # within a cell: strongest first
        c_sorted = cell[by_cell]
        start = np.r_[0, np.nonzero(c_sorted[1:] != c_sorted[:-1])[0] + 1]
        rank = np.empty(len(order), np.int64)
        rank[by_cell] = np.arange(len(order)) - np.repeat(start, np.diff(np.r_[start, len(order)]))
        keep = order[rank < per][: self.cfg.n_features]
        return [kps[i] for i in keep]

    # -- geometry ---------------------------------------------------------------------------------
    def match(self, cur: Features, ref: Features) -> tuple[np.ndarray, np.ndarray]:
        """Indices (cur, ref) of ratio-test matches to reference features that have depth."""
        rmask = ref.has_depth
        if len(cur.desc) < 2 or rmask.sum() < 2:
            return np.zeros(0, int), np.zeros(0, int)
        ridx = np.nonzero(rmask)[0]
        pairs = self.matcher.knnMatch(cur.desc, ref.desc[ridx], k=2)
        ci, ri = [], []
        for p in pairs:
            if len(p) == 2 and p[0].distance < self.cfg.ratio * p[1].distance:
                ci.append(p[0].queryIdx)
                ri.append(ridx[p[0].trainIdx])
        return np.array(ci, int), np.array(ri, int)

    def match_projection(self, cur: Features, ref: Features, T_cam_ref: np.ndarray, radius: float,
                         max_dist: int = 64, ratio: float = 0.9) -> tuple[np.ndarray, np.ndarray]:
        """ORB-SLAM's search by projection: the reference's 3-D points, projected with a predicted pose, match the
        frame's keypoints within ``radius`` px (smallest Hamming distance, under ``max_dist``, ``ratio`` to the second;
        each keypoint used once)."""
        ridx = np.nonzero(ref.has_depth)[0]
        if len(ridx) == 0 or len(cur.kps) == 0:
            return np.zeros(0, int), np.zeros(0, int)
        pc = ref.pts[ridx] @ T_cam_ref[:3, :3].T + T_cam_ref[:3, 3]
        front = pc[:, 2] > 0.1
        ridx, pc = ridx[front], pc[front]
        uv = self.cam.project(pc)
        inside = (uv[:, 0] >= 0) & (uv[:, 0] < self.cam.width) & (uv[:, 1] >= 0) & (uv[:, 1] < self.cam.height)
        ridx, uv = ridx[inside], uv[inside]
        if len(ridx) == 0:
            return np.zeros(0, int), np.zeros(0, int)
        ci, pi = search_by_projection(np.ascontiguousarray(uv, np.float64), ref.desc[ridx], cur.kps, cur.desc, float(radius),
                                      int(max_dist), float(ratio), self.cam.width, self.cam.height, POPCOUNT)
        return ci, ridx[pi]

    def refine(self, cur: Features, ref: Features, ci: np.ndarray, ri: np.ndarray, T_cam_ref: np.ndarray) -> PnPResult | None:
        """Motion-only refinement from a predicted pose (no RANSAC): inliers within 3x the threshold, LM, then the
        inliers within the threshold, LM again."""
        if len(ci) < max(6, self.cfg.min_inliers):
            return None
        obj, img = ref.pts[ri].astype(np.float64), cur.kps[ci].astype(np.float64)
        rvec = cv2.Rodrigues(T_cam_ref[:3, :3])[0]
        tvec = T_cam_ref[:3, 3].reshape(3, 1).astype(np.float64)
        for th in (3 * self.reproj, self.reproj, self.reproj):
            proj, _ = cv2.projectPoints(obj, rvec, tvec, self.K, None)
            inl = np.nonzero(np.linalg.norm(proj.reshape(-1, 2) - img, axis=1) < th)[0]
            if len(inl) < 6:
                return None
            rvec, tvec = cv2.solvePnPRefineLM(obj[inl], img[inl], self.K, None, rvec, tvec)
        proj, _ = cv2.projectPoints(obj, rvec, tvec, self.K, None)
        inl = np.nonzero(np.linalg.norm(proj.reshape(-1, 2) - img, axis=1) < self.reproj)[0]
        T = np.eye(4)
        T[:3, :3] = cv2.Rodrigues(rvec)[0]
        T[:3, 3] = tvec.ravel()
        if not np.isfinite(T).all():
            return None
        return PnPResult(T, len(inl), ci[inl], ri[inl])

    def track_guided(self, cur: Features, ref: Features, T_cam_ref_pred: np.ndarray) -> PnPResult | None:
        radius = 15.0 * self.cam.width / 640.0
        ci, ri = self.match_projection(cur, ref, T_cam_ref_pred, radius)
        r = self.refine(cur, ref, ci, ri, T_cam_ref_pred)
        if r is None or r.inliers < self.cfg.min_inliers:
            ci, ri = self.match_projection(cur, ref, T_cam_ref_pred, 3 * radius)  # a wider window
            r = self.refine(cur, ref, ci, ri, T_cam_ref_pred)
        return r

    def pnp(self, cur: Features, ref: Features, guess: np.ndarray | None = None) -> PnPResult | None:
        ci, ri = self.match(cur, ref)
        if len(ci) < max(6, self.cfg.min_inliers):
            return None
        obj = ref.pts[ri].astype(np.float64)
        img = cur.kps[ci].astype(np.float64)
        ok, rvec, tvec, inl = cv2.solvePnPRansac(obj, img, self.K, None, iterationsCount=self.cfg.pnp_iterations,
                                                 reprojectionError=self.reproj, confidence=0.999, flags=cv2.SOLVEPNP_AP3P)
        if not ok or inl is None or len(inl) < 6:
            return None
        inl = inl.ravel()
        rvec, tvec = cv2.solvePnPRefineLM(obj[inl], img[inl], self.K, None, rvec, tvec)
        # re-score the refined pose on all matches
        proj, _ = cv2.projectPoints(obj, rvec, tvec, self.K, None)
        err = np.linalg.norm(proj.reshape(-1, 2) - img, axis=1)
        inl = np.nonzero(err < self.reproj)[0]
        if len(inl) >= 6:
            rvec, tvec = cv2.solvePnPRefineLM(obj[inl], img[inl], self.K, None, rvec, tvec)
        T = np.eye(4)
        T[:3, :3] = cv2.Rodrigues(rvec)[0]
        T[:3, 3] = tvec.ravel()
        if not np.isfinite(T).all():
            return None
        return PnPResult(T, len(inl), ci[inl], ri[inl])

    # -- the loop ---------------------------------------------------------------------------------
    def _add_keyframe(self, frame: int, feats: Features, T_world: np.ndarray) -> int:
        key = len(self.keyframes)
        self.keyframes[key] = Keyframe(key, frame, feats, T_world.copy())
        self.graph.add_node(key, T_world)
        if key == 0 and self.cfg.planar_sigma_z > 0:
            z0 = float((T_world @ inverse(self.T_base_cam))[2, 3])
            self.graph.set_plane(self.T_base_cam, z0, self.cfg.planar_sigma_z, np.radians(self.cfg.planar_sigma_tilt_deg))
        if self.db is not None:
            self.db.add(key, feats.desc)
        elif self.cfg.loop_closure and len(self.keyframes) >= self.cfg.vocabulary_keyframes:
            self.voc = BinaryVocabulary(np.concatenate([k.feats.desc for k in self.keyframes.values()]), self.cfg.vocabulary_words)
            self.db = PlaceDatabase(self.voc)
            for k in self.keyframes.values():
                self.db.add(k.key, k.feats.desc)
        return key

    def _link(self, key: int, feats: Features) -> None:
        """Covisibility edges from a new keyframe to the two keyframes before its reference."""
        c = self.cfg
        for other in range(key - 2, key - 2 - c.covisibility_links, -1):
            if other < 0 or other not in self.keyframes:
                continue
            ref = self.keyframes[other]
            r = self.track_guided(feats, ref.feats, inverse(self.keyframes[key].T_world) @ ref.T_world)
            if r is not None and r.inliers >= c.min_inliers:
                self.graph.add_edge(other, key, inverse(r.T_cam_ref), c.odom_sigma_t, c.odom_sigma_r)
                self.kf_matches.append((other, key, r.ref_idx, r.inlier_idx))

    def _local_ba(self, key: int) -> None:
        """Local bundle adjustment (:class:`.bundle_adjustment.LocalBundleAdjuster`) of the ``ba_window`` latest
        keyframes with the ``ba_fixed`` keyframes before them held fixed, on a snapshot of their poses and matches.
        Its result is applied by :meth:`_apply_ba` when the next keyframe is made (or at :meth:`finish`), whether it
        ran inline or in the worker process (``ba_worker``): the result never depends on timing."""
        c = self.cfg
        keys = [k for k in range(key - c.ba_window - c.ba_fixed + 1, key + 1) if k in self.keyframes]
        if len(keys) < 2:
            return
        fixed = set(keys[: max(1, len(keys) - c.ba_window)])
        lo = keys[0]
        poses = {k: self.keyframes[k].T_world.copy() for k in keys}
        obs = {k: Observation(self.keyframes[k].feats.kps, self.keyframes[k].feats.pts[:, 2]) for k in keys}
        matches = [m for m in self.kf_matches[-8 * (c.ba_window + c.ba_fixed):] if m[0] >= lo and m[1] >= lo]
        if c.ba_worker:
            if self._ba_pool is None:
                import multiprocessing as mp
                from concurrent.futures import ProcessPoolExecutor

                self._ba_pool = ProcessPoolExecutor(1, mp_context=mp.get_context("spawn"))
            result = self._ba_pool.submit(run_local_ba, self.ba_params, poses, obs, matches, fixed)
        else:
            result = self.ba.optimize(poses, obs, matches, fixed)
        self._ba_pending = (keys, fixed, result)

    def _apply_ba(self) -> None:
        """Apply the pending local BA: its keyframes take the refined poses and the keyframe-to-keyframe edges among
        them the refined relative poses, so the pose graph (with and without loops) keeps the refinement."""
        if self._ba_pending is None:
            return
        keys, fixed, new = self._ba_pending
        self._ba_pending = None
        if not isinstance(new, dict):
            new = new.result()
        for k in keys:
            self.keyframes[k].T_world = new[k]
            self.graph.poses[k] = new[k].copy()
        for e in self.graph.edges:
            if not e.robust and e.i in new and e.j in new and not (e.i in fixed and e.j in fixed):
                e.T_ij = inverse(new[e.i]) @ new[e.j]

    def close(self) -> None:
        """Apply the pending BA and stop the worker process (if any)."""
        self._apply_ba()
        if self._ba_pool is not None:
            self._ba_pool.shutdown()
            self._ba_pool = None

    def __del__(self):
        pool = getattr(self, "_ba_pool", None)
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)

    def _detect_loop(self, key: int, feats: Features) -> tuple[int, int] | None:
        c = self.cfg
        if self.db is None or key - c.loop_min_gap < 0:
            return None
        found = None
        for cand, score in self.db.query(key, key - c.loop_min_gap, top=c.loop_candidates, min_score=c.loop_min_score):
            r = self.pnp(feats, self.keyframes[cand].feats)
            if r is None or r.inliers < c.loop_min_inliers:
                continue
            self.graph.add_edge(cand, key, inverse(r.T_cam_ref), c.loop_sigma_t, c.loop_sigma_r, robust=True)
            self.loops.append((key, cand, r.inliers))
            self.loop_matches.append((cand, key, r.ref_idx, r.inlier_idx))
            log.info("loop closure: keyframe %d <-> %d (score %.2f, %d inliers)", key, cand, score, r.inliers)
            found = found or (key, cand)
            if sum(1 for a, _, _ in self.loops if a == key) >= c.loop_max_edges:
                break
        if found:
            self.graph.optimize()
            for k, T in self.graph.poses.items():
                self.keyframes[k].T_world = T
        return found

    def _relocalize(self, feats: Features) -> tuple[int, PnPResult] | None:
        cands = sorted(self.keyframes)[-5:]
        if self.db is not None:
            tmp = PlaceDatabase(self.voc)
            tmp.voc = self.voc
            h = self.voc.histogram(feats.desc, add=False)
            tmp.keys, tmp.hists = list(self.db.keys) + [-1], list(self.db.hists) + [h]
            cands += [k for k, _ in tmp.query(-1, max(self.db.keys), top=4) if k >= 0]
        best = None
        for k in dict.fromkeys(cands):
            r = self.pnp(feats, self.keyframes[k].feats)
            if r is not None and r.inliers >= self.cfg.min_inliers and (best is None or r.inliers > best[1].inliers):
                best = (k, r)
        return best

    def track(self, rgb: np.ndarray | None, depth: np.ndarray | None, features: Features | None = None) -> TrackResult:
        """Process the next frame (``features``: its :meth:`features`, already extracted; then rgb and depth are
        not read)."""
        feats = self.features(rgb, depth) if features is None else features
        self.last_features = feats
        idx = len(self.frames)
        c = self.cfg
        if self.ref is None:
            if feats.has_depth.sum() < c.min_inliers:
                self.frames.append(None)
                self.lost += 1
                log.warning("frame %d: %d features with depth, too few to start", idx, int(feats.has_depth.sum()))
                return TrackResult("lost", None, 0, None)
            self.ref = self._add_keyframe(idx, feats, self.T0)
            self.frames.append((self.ref, np.eye(4)))
            self.last_T = self.T0.copy()
            return TrackResult("init", self.T0.copy(), len(feats.kps), self.ref)
        kf = self.keyframes[self.ref]
        r = None
        if len(feats.kps) >= c.min_inliers:
            if self.last_T is not None:  # constant-velocity prediction, matched by projection
                pred = self.last_T @ self.velocity
                r = self.track_guided(feats, kf.feats, inverse(pred) @ kf.T_world)
            if r is None or r.inliers < c.min_inliers:
                r = self.pnp(feats, kf.feats)
        status = "ok"
        if r is None or r.inliers < c.min_inliers:
            rel = self._relocalize(feats) if len(feats.kps) >= c.min_inliers else None
            if rel is None:
                self.frames.append(None)
                self.lost += 1
                self.last_T = None
                log.warning("frame %d: tracking lost (%d inliers)", idx, 0 if r is None else r.inliers)
                return TrackResult("lost", None, 0 if r is None else r.inliers, None)
            self.ref, r = rel
            self.ref_inliers = None
            kf = self.keyframes[self.ref]
            status = "relocalized"
            self.relocalized += 1
        T_kf_cam = inverse(r.T_cam_ref)
        T_world = kf.T_world @ T_kf_cam
        self.velocity = inverse(self.last_T) @ T_world if self.last_T is not None else np.eye(4)
        self.last_T = T_world
        moved = np.linalg.norm(T_kf_cam[:3, 3])
        turned = np.degrees(np.arccos(np.clip((np.trace(T_kf_cam[:3, :3]) - 1) / 2, -1, 1)))
        loop = None
        if self.ref_inliers is None:
            self.ref_inliers = r.inliers
        if (r.inliers < c.kf_min_inliers or r.inliers < c.kf_inlier_ratio * self.ref_inliers or moved > c.kf_translation
                or turned > c.kf_rotation_deg):
            self.ref_inliers = None
            prev = self.ref
            self._apply_ba()  # the previous keyframe's local BA, then this keyframe from its refined reference
            T_world = self.keyframes[prev].T_world @ T_kf_cam
            key = self._add_keyframe(idx, feats, T_world)
            self.graph.add_edge(prev, key, T_kf_cam, c.odom_sigma_t, c.odom_sigma_r)
            self.kf_matches.append((prev, key, r.ref_idx, r.inlier_idx))
            self._link(key, feats)
            self.ref = key
            self.frames.append((key, np.eye(4)))
            loop = self._detect_loop(key, feats) if c.loop_closure else None
            if self.ba is not None:
                self._local_ba(key)
            T_world = self.keyframes[key].T_world
            self.last_T = T_world.copy()
            return TrackResult("new_keyframe" if status == "ok" else status, T_world.copy(), r.inliers, key, loop)
        self.frames.append((self.ref, T_kf_cam))
        return TrackResult(status, T_world, r.inliers, self.ref)

    def track_stream(self, frames: Iterable[tuple[np.ndarray, np.ndarray]]) -> Iterator[TrackResult]:
        """:meth:`track` over an iterable of (rgb, depth), one result per frame. With ``feature_thread``, the next
        frame's ORB features are extracted in a thread while the current frame is tracked (OpenCV releases the GIL,
        so on two cores the two overlap, as ORB-SLAM2's tracking and its feature extraction do); the results are
        the same as frame by frame."""
        if not self.cfg.feature_thread:
            for rgb, depth in frames:
                yield self.track(rgb, depth)
            return
        it = iter(frames)
        with ThreadPoolExecutor(1, thread_name_prefix="orb") as pool:
            nxt = next(it, None)
            pending = None if nxt is None else pool.submit(self.features, *nxt)
            while pending is not None:
                feats = pending.result()
                nxt = next(it, None)
                pending = None if nxt is None else pool.submit(self.features, *nxt)
                yield self.track(None, None, features=feats)

    def finish(self) -> None:
        """The pending local BA, then the final pose-graph optimization over every edge and, after loop closures,
        the global bundle adjustment (``global_ba``)."""
        self.close()
        if len(self.keyframes) > 1:
            self.graph.optimize()
            for k, T in self.graph.poses.items():
                self.keyframes[k].T_world = T
            if self.cfg.global_ba and self.loops and self.ba is not None:
                self.global_ba()

    def global_ba(self) -> None:
        """ORB-SLAM2's full BA after a loop closure (Mur-Artal and Tardos 2017, Section IV-C): every keyframe and
        every map point of the tracking, covisibility and loop matches, from the pose graph's solution, with the
        first keyframe held fixed. The keyframes take the refined poses; the pose graph's edges are left as they
        are (the trajectory without loop closures does not see the loops through them)."""
        keys = sorted(self.keyframes)
        poses = {k: self.keyframes[k].T_world for k in keys}
        obs = {k: Observation(self.keyframes[k].feats.kps, self.keyframes[k].feats.pts[:, 2]) for k in keys}
        ba = LocalBundleAdjuster(self.cam, self.cfg.ba_baseline, self.ba_params[2], iterations=self.cfg.global_ba_iterations,
                                 solver=self.cfg.ba_solver)
        new = ba.optimize(poses, obs, self.kf_matches + self.loop_matches, {keys[0]})
        for k in keys:
            self.keyframes[k].T_world = new[k]
            self.graph.poses[k] = new[k].copy()

    def poses_without_loops(self) -> dict[int, np.ndarray]:
        """The keyframe poses of the pose graph optimized without its loop edges (what a run with loop closure off
        gives: tracking never depends on the loops, and frames are kept relative to their keyframes)."""
        g = PoseGraph()
        for k, kf in self.keyframes.items():
            g.add_node(k, kf.T_world)
        if self.graph.plane is not None:
            g.set_plane(*self.graph.plane)
        g.edges = [e for e in self.graph.edges if not e.robust]
        g.optimize()
        return g.poses

    def trajectory(self, keyframe_poses: dict[int, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(frame indices (M,), camera poses (M, 4, 4)) of the tracked frames, with the keyframes' current poses (or
        ``keyframe_poses``, e.g. :meth:`poses_without_loops`)."""
        idx, poses = [], []
        for i, f in enumerate(self.frames):
            if f is None:
                continue
            idx.append(i)
            T_kf = self.keyframes[f[0]].T_world if keyframe_poses is None else keyframe_poses[f[0]]
            poses.append(T_kf @ f[1])
        return np.array(idx, int), np.array(poses).reshape(-1, 4, 4)
