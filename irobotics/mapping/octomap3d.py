"""The optional 3-D map: an OctoMap (Hornung et al., Autonomous Robots 2013, through pyoctomap) of the depth
images at the estimated camera poses, the volumetric counterpart of the 2-D grid (the octree map the related work
of Alban et al., Section II, projects to 2-D). Every ``every``-th frame's depth (every ``stride``-th pixel, up to
``max_range`` m) is inserted as a point cloud from the camera's centre (free along the rays, occupied at the ends)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from irobotics.robots.diff_drive.camera import CameraIntrinsics


def build_octomap(seq, cam: CameraIntrinsics, frame_idx, T_world_cams, resolution: float = 0.05, every: int = 5,
                  stride: int = 8, max_range: float = 3.5):
    import pyoctomap

    tree = pyoctomap.OcTree(resolution)
    for k, T in list(zip(frame_idx, T_world_cams))[::every]:
        _, depth = seq.frame(int(k))
        pts, _ = cam.backproject(depth, stride)
        pts = pts[pts[:, 2] <= max_range]
        if len(pts):
            w = pts @ T[:3, :3].T + T[:3, 3]
            tree.insertPointCloud(np.ascontiguousarray(w, dtype=np.float64), np.asarray(T[:3, 3], dtype=np.float64), max_range)
    tree.updateInnerOccupancy()
    return tree


def save_octomap(tree, path) -> Path:
    """The octree as OctoMap's binary ``.bt`` file (octovis and ROS octomap_server read it)."""
    path = Path(path)
    tree.writeBinary(str(path))
    return path
