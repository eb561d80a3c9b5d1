"""Pose-graph optimization of the keyframes with GTSAM (Dellaert; the role of ORB-SLAM2's essential-graph
optimization after a loop closure, Mur-Artal and Tardos 2017, Section III-D).

Nodes are keyframe poses T_world_kf (gtsam.Pose3); the first is held by a tight prior. Edges are the relative
poses T_i_j measured by PnP between keyframes (consecutive and covisible keyframes; loop closures under a
Cauchy robust kernel so that one wrong loop cannot bend the whole map). Levenberg-Marquardt minimizes
sum ||log(T_ij^-1 T_i^-1 T_j)||^2_Sigma over the edges (GTSAM's tangent order: rotation, then translation).
"""

from __future__ import annotations

from dataclasses import dataclass

import gtsam
import numpy as np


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
        params = gtsam.LevenbergMarquardtParams()
        params.setMaxIterations(iterations)
        result = gtsam.LevenbergMarquardtOptimizer(graph, init, params).optimize()
        for k in self.poses:
            self.poses[k] = result.atPose3(k).matrix()
        return float(graph.error(result))
