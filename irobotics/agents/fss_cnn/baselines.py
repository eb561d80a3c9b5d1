"""Baselines of the FSS-CNN learning curves; each sees exactly the patterns the FSS-CNN was shown.

* :class:`NearestNeighbour`: 1-NN on the binary pixels (Hamming distance, ties to the earliest pattern).
* :class:`HammingClusterer`: the SOS's Hamming/MAXNET clusterer alone, on raw pixels (ART1-like):
  one labelled :class:`irobotics.agents.fss_cnn.sos.Stage` with the top-stage vigilance, the same
  recall/training loop as the FSS-CNN (a pattern trains only when not recognized), recall by eq.
  (2)-(3) scores and MAXNET.
* :func:`train_small_cnn`: a small CNN trained from scratch (conv 16 - pool - conv 32 - pool - linear),
  Adam, ``steps`` mini-batches of the presented patterns.
* :class:`ScatteringLogReg`: a fixed wavelet scattering transform (Bruna and Mallat 2013; kymatio's NumPy
  frontend, J = 2, L = 8: 81 channels of 4x4 for a 19x19 pattern) and multinomial logistic regression on the
  standardised coefficients (scikit-learn, C = 1): nothing is learned below the classifier, as in the FSS-CNN's
  frozen lower stages, but the features are designed, not clustered.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn as nn

from irobotics.agents.common.guard import check_finite_values
from irobotics.agents.fss_cnn.sos import EPSILON, Stage, hamming_scores, match_score, maxnet


class NearestNeighbour:
    def __init__(self, x: np.ndarray, y: np.ndarray):
        self.x = np.asarray(x, bool).reshape(len(x), -1)
        self.y = np.asarray(y, np.int64)

    def predict(self, x: np.ndarray, batch: int = 512, device="cpu") -> np.ndarray:
        t = torch.from_numpy(self.x.astype(np.float32)).to(device)
        out = []
        for i in range(0, len(x), batch):
            q = torch.from_numpy(np.asarray(x[i: i + batch], np.float32).reshape(-1, self.x.shape[1])).to(device)
            # HD = |q| + |t| - 2 q.t
            hd = q.sum(1, keepdim=True) + t.sum(1)[None] - 2 * q @ t.T
            out.append(self.y[hd.argmin(1).cpu().numpy()])
        return np.concatenate(out) if out else np.zeros(0, np.int64)


class HammingClusterer:
    """Labelled Hamming/MAXNET clusters on pixels (no CNN)."""

    def __init__(self, n_classes: int, vigilance: float = 0.9, seed: int = 0, **stage_kw):
        self.n_classes = n_classes
        self.stage = Stage(361, vigilance, labelled=True, rng=np.random.default_rng(seed), **stage_kw)
        self.maxnet_eta_scale = stage_kw.get("maxnet_eta_scale", 0.9)

    def _scores(self, x: np.ndarray) -> np.ndarray:
        w = self.stage.weights[self.stage.active]
        lab = self.stage.labels[self.stage.active]
        s = hamming_scores(w, np.asarray(x, np.float64).reshape(len(x), -1), EPSILON)
        c = np.zeros((len(x), self.n_classes))
        for k in np.unique(lab):
            c[:, k] = s[:, lab == k].max(1)
        return c

    def predict(self, x: np.ndarray) -> np.ndarray:
        if self.stage.size == 0:
            return np.full(len(x), -1, np.int64)
        c = self._scores(x)
        out = np.argmax(c, 1)
        ok = c.max(1) > 0
        if ok.any():
            out[ok] = maxnet(c[ok], self.maxnet_eta_scale / c.shape[1], max_iter=1000)
        return out

    def learn(self, x: np.ndarray, y: int) -> None:
        v = np.asarray(x, np.float64).reshape(-1)
        if self.stage.size:
            pred = int(self.predict(v[None])[0])
            same = np.flatnonzero(self.stage.active & (self.stage.labels == y))
            if pred == y and len(same) and match_score(v, self.stage.weights[same]).max() >= self.stage.vigilance:
                return
        self.stage.present(v, label=y)


class ScatteringLogReg:
    """Wavelet scattering (``J`` scales, ``L`` orientations) + logistic regression, fitted on the presented patterns."""

    def __init__(self, J: int = 2, L: int = 8, C: float = 1.0, size: int = 19):
        from kymatio.scattering2d.frontend.numpy_frontend import ScatteringNumPy2D

        self.scattering = ScatteringNumPy2D(J=J, shape=(size, size), L=L)
        self.C = C
        self.model = None
        self.single = None

    def transform(self, x: np.ndarray, batch: int = 512) -> np.ndarray:
        x = np.asarray(x, np.float32)
        out = [self.scattering(x[i: i + batch]).reshape(len(x[i: i + batch]), -1) for i in range(0, len(x), batch)]
        return np.concatenate(out) if out else np.zeros((0, 0), np.float32)

    def fit(self, x: np.ndarray, y: np.ndarray) -> "ScatteringLogReg":
        from sklearn.linear_model import LogisticRegression
        from sklearn.pipeline import make_pipeline
        from sklearn.preprocessing import StandardScaler

        y = np.asarray(y, np.int64)
        if len(np.unique(y)) < 2:  # one class seen so far: it is the answer
            self.model, self.single = None, int(y[0])
            return self
        self.model = make_pipeline(StandardScaler(), LogisticRegression(C=self.C, max_iter=2000))
        self.model.fit(self.transform(x), y)
        self.single = None
        return self

    def predict(self, x: np.ndarray) -> np.ndarray:
        if self.model is None:
            if self.single is None:
                raise ValueError("ScatteringLogReg: fit() first")
            return np.full(len(x), self.single, np.int64)
        return self.model.predict(self.transform(x)).astype(np.int64)


class SmallCNN(nn.Module):
    def __init__(self, n_classes: int):
        super().__init__()
        self.body = nn.Sequential(nn.Conv2d(1, 16, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                                  nn.Conv2d(16, 32, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2),
                                  nn.Flatten(), nn.Dropout(0.25), nn.Linear(32 * 4 * 4, n_classes))

    def forward(self, x):
        return self.body(x)


def train_small_cnn(x: np.ndarray, y: np.ndarray, n_classes: int, seed: int, steps: int = 300, lr: float = 3e-3,
                    batch: int = 64, device="cpu") -> SmallCNN:
    """The small CNN trained on ``device`` (initialised on the CPU, then moved; the batches are drawn on the CPU
    from ``seed`` and moved)."""
    g = torch.Generator().manual_seed(seed)
    torch.manual_seed(seed)
    net = SmallCNN(n_classes).to(device)
    opt = torch.optim.Adam(net.parameters(), lr=lr, weight_decay=1e-4)
    xt = torch.from_numpy(np.asarray(x, np.float32))[:, None]
    yt = torch.from_numpy(np.asarray(y, np.int64))
    net.train()
    for step in range(steps):
        idx = torch.randint(0, len(xt), (min(batch, len(xt)),), generator=g)
        loss = nn.functional.cross_entropy(net(xt[idx].to(device)), yt[idx].to(device))
        check_finite_values({"loss": loss.detach()}, "small_cnn", step + 1)
        opt.zero_grad()
        loss.backward()
        opt.step()
    net.eval()
    return net


def predict_small_cnn(net: SmallCNN, x: np.ndarray) -> np.ndarray:
    dev = next(net.parameters()).device
    with torch.no_grad():
        return net(torch.from_numpy(np.asarray(x, np.float32))[:, None].to(dev)).argmax(1).cpu().numpy()
