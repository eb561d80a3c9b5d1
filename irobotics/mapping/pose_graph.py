"""Pose-graph optimization of the keyframes with GTSAM (Dellaert; the role of ORB-SLAM2's essential-graph
optimization after a loop closure, Mur-Artal and Tardos 2017, Section III-D).

Nodes are keyframe poses T_world_kf (gtsam.Pose3); the first is held by a tight prior. Edges are the relative
poses T_i_j measured by PnP between keyframes (consecutive and covisible keyframes; loop closures under a
Cauchy robust kernel so that one wrong loop cannot bend the whole map). Levenberg-Marquardt minimizes
sum ||log(T_ij^-1 T_i^-1 T_j)||^2_Sigma over the edges (GTSAM's tangent order: rotation, then translation).

Planar prior (:meth:`PoseGraph.set_plane`, a ground robot on a flat floor): each keyframe's base pose
T_world_base = T_world_cam T_base_cam^-1 gets a unary factor that holds its height to ``z0`` and its roll and pitch
to zero within ``sigma_z`` and ``sigma_tilt``, leaving x, y and yaw free -- the soft SE(2) constraint of
ground-vehicle visual SLAM (cf. Zheng and Liu, "Visual-odometric localization and mapping for ground vehicles
using SE(2)-XYZ constraints", ICRA 2019). It is a
``PriorFactorPose3`` on the camera pose at the planar projection of the current pose, with the information
Ad^T diag(1/sigma_tilt^2, 1/sigma_tilt^2, ~0, ~0, ~0, 1/sigma_z^2) Ad (Ad the adjoint of T_base_cam, which maps the
camera's tangent space to the base's); the targets are re-projected and the graph solved once more.
"""

from __future__ import annotations

from dataclasses import dataclass

import gtsam
import numpy as np

from irobotics.mapping.tf import inverse


@dataclass
class Edge:
    i: int
    j: int
    T_ij: np.ndarray  # pose of keyframe j in keyframe i's frame
    sigma_t: float
    sigma_r: float
    robust: bool = False


class PoseGraph:
    def __init__(self, kernel: float = 5.0):
        self.kernel = kernel  # Cauchy scale, in sigmas of the whitened loop residual
        self.poses: dict[int, np.ndarray] = {}
        self.edges: list[Edge] = []
        self.plane: tuple[np.ndarray, float, float, float] | None = None  # (T_base_cam, z0, sigma_z, sigma_tilt)

    def set_plane(self, T_base_cam: np.ndarray, z0: float, sigma_z: float, sigma_tilt: float) -> None:
        """Hold every keyframe's base to the floor plane z = ``z0`` (m) with zero roll and pitch, within
        ``sigma_z`` (m) and ``sigma_tilt`` (rad)."""
        if not (sigma_z > 0 and sigma_tilt > 0):
            raise ValueError(f"pose graph: planar sigmas must be > 0, got {sigma_z}, {sigma_tilt}")
        self.plane = (np.asarray(T_base_cam, float).copy(), float(z0), float(sigma_z), float(sigma_tilt))
        self._T_cam_base = inverse(self.plane[0])

    def planar_target(self, T_world_cam: np.ndarray) -> np.ndarray:
        """The camera pose whose base has the x, y and yaw of ``T_world_cam``'s base, height z0, no roll or pitch."""
        T_bc, z0 = self.plane[0], self.plane[1]
        B = T_world_cam @ self._T_cam_base
        yaw = np.arctan2(B[1, 0], B[0, 0])
        c, s = np.cos(yaw), np.sin(yaw)
        B0 = np.array([[c, -s, 0.0, B[0, 3]], [s, c, 0.0, B[1, 3]], [0.0, 0.0, 1.0, z0], [0.0, 0.0, 0.0, 1.0]])
        return B0 @ T_bc

    def _plane_noise(self):
        T_bc, _, sz, st = self.plane
        Ad = gtsam.Pose3(T_bc).AdjointMap()  # camera tangent -> base tangent
        info_base = np.diag([1 / st**2, 1 / st**2, 1e-9, 1e-9, 1e-9, 1 / sz**2])
        return gtsam.noiseModel.Gaussian.Information(Ad.T @ info_base @ Ad)

    def add_node(self, key: int, T_world: np.ndarray) -> None:
        self.poses[key] = np.asarray(T_world, dtype=float).copy()

    def add_edge(self, i: int, j: int, T_ij: np.ndarray, sigma_t: float, sigma_r: float, robust: bool = False) -> None:
        if not np.isfinite(T_ij).all():
            raise ValueError(f"pose graph: edge {i}->{j} is not finite")
        self.edges.append(Edge(i, j, np.asarray(T_ij, dtype=float).copy(), sigma_t, sigma_r, robust))

    def optimize(self, fixed: int | None = None, iterations: int = 100) -> float:
        """Optimize in place; returns the final error. ``fixed``: the key held by the prior (the smallest).

        With robust (loop) edges the graph is solved twice: first with every edge Gaussian, which pulls a drifted
        loop shut (a Cauchy kernel would all but ignore a correct loop whose residual is still many sigmas), then
        with the Cauchy kernel from there, which leaves out loops that disagree with the rest of the graph."""
        if not self.poses:
            return 0.0
        if any(e.robust for e in self.edges):
            self._solve(fixed, iterations, robust=False)
        if self.plane is not None:  # solve, project the targets again from there, solve again
            self._solve(fixed, iterations, robust=True)
        return self._solve(fixed, iterations, robust=True)

    def _solve(self, fixed, iterations: int, robust: bool) -> float:
        graph = gtsam.NonlinearFactorGraph()
        init = gtsam.Values()
        for k, T in self.poses.items():
            init.insert(k, gtsam.Pose3(T))
        anchor = min(self.poses) if fixed is None else fixed
        graph.add(gtsam.PriorFactorPose3(anchor, gtsam.Pose3(self.poses[anchor]), gtsam.noiseModel.Isotropic.Sigma(6, 1e-6)))
        for e in self.edges:
            noise = gtsam.noiseModel.Diagonal.Sigmas(np.array([e.sigma_r] * 3 + [e.sigma_t] * 3))
            if e.robust and robust:
                noise = gtsam.noiseModel.Robust.Create(gtsam.noiseModel.mEstimator.Cauchy.Create(self.kernel), noise)
            graph.add(gtsam.BetweenFactorPose3(e.i, e.j, gtsam.Pose3(e.T_ij), noise))
        if self.plane is not None:
            plane = self._plane_noise()
            for k, T in self.poses.items():
                if k != anchor:
                    graph.add(gtsam.PriorFactorPose3(k, gtsam.Pose3(self.planar_target(T)), plane))
        params = gtsam.LevenbergMarquardtParams()
        params.setMaxIterations(iterations)
        result = gtsam.LevenbergMarquardtOptimizer(graph, init, params).optimize()
        for k in self.poses:
            self.poses[k] = result.atPose3(k).matrix()
        return float(graph.error(result))
