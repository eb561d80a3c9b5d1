"""Depth noise of a real structured-light / active-stereo RGB-D sensor, applied to the renderer's exact depth.

- Axial noise growing with the square of depth: sigma_z(z) = a + b (z - 0.4)^2 (Nguyen, Izadi, Lovell, 3DIMPVT
  2012, measured on a Kinect: a = 0.0012 m, b = 0.0019 1/m).
- Quantization of stereo depth: depth comes from a disparity d = bf / z measured in steps of ``subpixel`` px,
  so z is quantized to bf / (round(d / subpixel) subpixel) (the step grows as z^2); bf is the sensor's native
  focal length times its baseline (Table XI: bf ~ 30.8 px m for the D435 at 640x480), whatever the resolution
  the images are delivered at.
- Dropouts: no depth beyond ``range_max`` or under ``range_min``, at depth edges (pixels whose 3x3
  neighbourhood spans more than ``edge_jump`` m lose their depth with probability ``edge_dropout``) and at
  random (``dropout``).
Invalid pixels are 0 (the TUM RGB-D and ROS convention).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DepthNoise:
    a: float = 0.0012
    b: float = 0.0019
    subpixel: float = 0.125  # disparity step, px
    range_min: float = 0.2
    range_max: float = 6.0
    edge_jump: float = 0.1
    edge_dropout: float = 0.6
    dropout: float = 0.005
    enabled: bool = True
    bf: float = 616.2 * 0.05  # native f_x (px) times baseline (m)

    def apply(self, depth: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        z = np.asarray(depth, dtype=np.float64).copy()
        valid = np.isfinite(z) & (z >= self.range_min) & (z <= self.range_max)
        if not self.enabled:
            return np.where(valid, z, 0.0).astype(np.float32)
        pad = np.pad(np.where(valid, z, 0.0), 1, mode="edge")
        h, w = z.shape
        win = np.stack([pad[i:i + h, j:j + w] for i in range(3) for j in range(3)])
        edge = (win.max(0) - win.min(0)) > self.edge_jump
        noisy = z + rng.normal(size=z.shape) * (self.a + self.b * (z - 0.4) ** 2)
        if self.subpixel > 0:
            bf = self.bf
            disp = np.round(bf / np.maximum(noisy, 1e-3) / self.subpixel) * self.subpixel
            noisy = bf / np.maximum(disp, self.subpixel)
        drop = (edge & (rng.random(z.shape) < self.edge_dropout)) | (rng.random(z.shape) < self.dropout)
        keep = valid & ~drop & (noisy > 0)
        return np.where(keep, noisy, 0.0).astype(np.float32)
