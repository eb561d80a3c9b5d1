"""Teaching demonstrations of the RA605 as a LeRobotDataset (lerobot 0.4.4, local ``root``, never the hub).

Paper: Tsai et al., iRobotics 2(3), 2019, Section VI / VIII-B: the arm is taught by hand in torque mode;
the taught path is then replayed by the position controller. This module stores what a teaching run
saw and replays it:

* features: ``observation.state`` (q, 6, rad), ``observation.velocity`` (qd, 6), ``observation.tcp``
  (probe tip position, 3, m), ``observation.wrench`` (hand wrench from the F/T sensor, flange frame, 6),
  ``action`` (the joint-position target of the next frame: the next recorded q, 6, rad - what the
  position controller must track to replay the demonstration). No images, so no video encoding.
* :func:`record_demonstrations` writes one episode per trace and finalises the parquet files;
  :func:`load_demonstrations` reads them back with ``LeRobotDataset(repo_id, root=...)``.
  :func:`irobotics.envs.arm.replay.replay` drives the MuJoCo arm through the recorded actions.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

FEATURES = {
    "observation.state": {"dtype": "float32", "shape": (6,), "names": [f"j{i}" for i in range(1, 7)]},
    "observation.velocity": {"dtype": "float32", "shape": (6,), "names": [f"j{i}" for i in range(1, 7)]},
    "observation.tcp": {"dtype": "float32", "shape": (3,), "names": ["x", "y", "z"]},
    "observation.wrench": {"dtype": "float32", "shape": (6,), "names": ["fx", "fy", "fz", "mx", "my", "mz"]},
    "action": {"dtype": "float32", "shape": (6,), "names": [f"j{i}" for i in range(1, 7)]},
}
TASK = "force-compliance teaching of the HIWIN RA605"
REPO_ID = "local/ra605_teaching"


def _offline() -> None:
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("HF_DATASETS_OFFLINE", "1")


def frames_from_trace(trace: dict, dt: float, fps: int) -> dict[str, np.ndarray]:
    """Subsample a 1 kHz env trace (keys q, qd, p, ft) to ``fps``; action = next frame's q."""
    stride = int(round(1.0 / (dt * fps)))
    if stride < 1 or abs(stride * dt * fps - 1.0) > 1e-6:
        raise ValueError(f"fps {fps} is not an integer divisor of the control rate {1 / dt:.0f} Hz")
    q = np.asarray(trace["q"])[::stride]
    if len(q) < 2:
        raise ValueError("trace too short to record (need at least two frames)")
    out = {
        "observation.state": q,
        "observation.velocity": np.asarray(trace["qd"])[::stride],
        "observation.tcp": np.asarray(trace["p"])[::stride],
        "observation.wrench": np.asarray(trace["ft"])[::stride],
    }
    out["action"] = np.concatenate([q[1:], q[-1:]], axis=0)
    return {k: v.astype(np.float32) for k, v in out.items()}


def record_demonstrations(episodes: list[dict[str, np.ndarray]], root: str | Path, fps: int, repo_id: str = REPO_ID):
    """Write episodes (dicts of equal-length arrays, keys of :data:`FEATURES`) to a new local dataset."""
    _offline()
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    root = Path(root)
    if root.exists() and any(root.iterdir()):
        raise FileExistsError(f"{root} exists and is not empty; LeRobotDataset.create needs a fresh folder")
    if root.exists():
        root.rmdir()
    ds = LeRobotDataset.create(repo_id=repo_id, fps=fps, features=FEATURES, root=root, robot_type="hiwin_ra605",
                               use_videos=False)
    for ep in episodes:
        n = len(ep["action"])
        for k in FEATURES:
            arr = np.asarray(ep[k])
            if arr.shape != (n, *FEATURES[k]["shape"]) or not np.all(np.isfinite(arr)):
                raise ValueError(f"{k}: expected finite ({n}, {FEATURES[k]['shape'][0]}), got {arr.shape}")
        for i in range(n):
            ds.add_frame({**{k: np.asarray(ep[k][i], np.float32) for k in FEATURES}, "task": TASK})
        ds.save_episode()
    ds.finalize()
    return ds


def load_demonstrations(root: str | Path, repo_id: str = REPO_ID) -> list[dict[str, np.ndarray]]:
    """Episodes of a local dataset as dicts of numpy arrays (plus ``fps``)."""
    _offline()
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    ds = LeRobotDataset(repo_id, root=Path(root))
    table = ds.hf_dataset.with_format("numpy")
    ep_index = np.asarray(table["episode_index"])
    out = []
    for e in np.unique(ep_index):
        sel = np.nonzero(ep_index == e)[0]
        ep = {k: np.stack(np.asarray(table[k])[sel]) if np.asarray(table[k]).dtype == object else np.asarray(table[k])[sel]
              for k in FEATURES}
        ep["frame_index"] = np.asarray(table["frame_index"])[sel]
        ep["fps"] = ds.fps
        out.append(ep)
    return out
