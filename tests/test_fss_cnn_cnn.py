"""FSS-CNN S/C-cell stages against independent oracles (torch's conv2d and max_pool2d), and the fast recall
over the active planes against the Pearson match of the full feature vectors (sos.match_score), and the
bfloat16 top stage of predict against float64 products and the float32 path."""

from pathlib import Path

import numpy as np
import pytest
import torch
import torch.nn.functional as F

import irobotics
from irobotics.agents.fss_cnn import FSSCNNClassifier, online
from irobotics.agents.fss_cnn.cnn import s_and_c_cells
from irobotics.agents.fss_cnn.sos import match_score
from irobotics.datasets import mnist
from irobotics.datasets.laser_patterns import CLASSES, generate

ROOT = Path(__file__).resolve().parents[1]


def oracle_s_and_c(x, kernels, theta):
    """Section II's S-cell (thresholded kernel/patch cosine) with conv2d, then 3x3/2 max pooling."""
    k = kernels.shape[-1]
    unit = kernels / kernels.flatten(1).norm(dim=1)[:, None, None, None]
    cos = F.conv2d(x, unit, padding=k // 2) / (F.conv2d(x * x, torch.ones(1, x.shape[1], k, k), padding=k // 2).sqrt() + 1e-9)
    s = (cos - theta).clamp(min=0) / (1 - theta)
    return F.max_pool2d(s, 3, 2, 1), s.amax((2, 3))


def test_s_and_c_cells_match_conv2d_and_max_pool2d():
    g = torch.Generator().manual_seed(0)
    for shape, kernels, theta in (((7, 1, 19, 19), torch.rand(5, 1, 5, 5, generator=g), 0.7),
                                  ((4, 3, 10, 10), torch.rand(6, 3, 3, 3, generator=g), 0.5)):
        x = (torch.rand(shape, generator=g) > 0.7).float() * torch.rand(shape, generator=g)
        x[0] = 0  # an empty input answers 0 everywhere
        c, whole = s_and_c_cells(x, kernels, theta, whole_retina=True)
        c_ref, whole_ref = oracle_s_and_c(x, kernels, theta)
        assert c.shape == c_ref.shape == (shape[0], len(kernels), (shape[2] + 1) // 2, (shape[3] + 1) // 2)
        torch.testing.assert_close(c, c_ref, atol=2e-6, rtol=0)
        torch.testing.assert_close(whole, whole_ref, atol=2e-6, rtol=0)
        assert float(c[0].abs().max()) == 0.0 and float(c.max()) > 0


@pytest.mark.slow
def test_recall_over_active_planes_equals_the_full_pearson_match():
    x, y = generate(40, seed=11)
    clf = FSSCNNClassifier(CLASSES, {"global_weight": 0.3, "c2_weight": 0.5}, seed=1)
    clf.fit_online(x, y)
    # prune two stage-1 planes and one stage-2 plane by hand: their responses must be exactly zero
    clf.stage1.active[[0, 2]] = False
    clf.stage2.active[1] = False
    clf._set_kernels()
    clf._rebuild_top()
    hx, _ = generate(64, seed=12)
    xc = clf._prepare(hx)
    full = clf.net.features(xc)
    compact = clf.net.features(xc, compact=True)
    cols = clf.net.feature_columns()
    assert full.shape[1] == clf.net.feature_dim and compact.shape[1] == len(cols) < full.shape[1]
    np.testing.assert_array_equal(full[:, cols], compact)
    off = np.setdiff1d(np.arange(full.shape[1]), cols)
    assert len(off) and not full[:, off].any()
    # C3 = per class, the best Pearson match over that class's active S3 cells
    w, labels, active = clf.stage3.weights, clf.stage3.labels, clf.stage3.active
    want = np.zeros((len(hx), len(CLASSES)))
    for i, f in enumerate(full):
        m = np.where(active, match_score(f, w), 0.0)
        for c in range(len(CLASSES)):
            want[i, c] = m[labels == c].max(initial=0.0)
    np.testing.assert_allclose(clf.scores(hx), want, atol=2e-5)
    np.testing.assert_array_equal(clf.predict(hx), want.argmax(1))


def test_bf16_dot_error_bounds_bfloat16_products():
    g = torch.Generator().manual_seed(3)
    for n in (25, 3200):
        x, y = torch.rand(64, n, generator=g), torch.rand(n, 48, generator=g) - 0.3
        exact = x.double() @ y.double()
        err = ((x.bfloat16() @ y.bfloat16()).double() - exact).abs()
        assert (err <= online.bf16_dot_error(n) * (x.double().abs() @ y.double().abs())).all()
        assert err.max() > 0  # the products really were rounded
    assert online.bf16_dot_error(3200) < 0.013


@pytest.mark.slow
def test_bf16_top_stage_gives_the_float32_winners(monkeypatch):
    """predict's bfloat16 top stage recomputes in float32 every row whose two best classes are within the
    error bound: its winners equal the float32 path's on all 8,000 digits, while without that fallback some
    would change class (so the comparison can fail)."""
    clf = irobotics.load_checkpoint(ROOT / "checkpoints/fss_cnn_digits")
    d = mnist.load_vendored()
    x = np.concatenate([d["test_x"], d["train_x"]])
    clf.bf16_top = False
    want = clf.predict(x)
    clf.bf16_top = True
    np.testing.assert_array_equal(clf.predict(x), want)
    monkeypatch.setattr(online, "bf16_dot_error", lambda n: -1.0)  # no row is ever recomputed
    assert (clf.predict(x) != want).sum() > 0


def test_deformed_variants_are_the_shifts_and_scalings_about_the_centre():
    from irobotics.agents.fss_cnn.cnn import deformed_variants

    x = np.zeros((19, 19), bool)
    x[9, 9] = x[9, 17] = x[3, 5] = True
    v = deformed_variants(x, 1, [0.5, 1.5])
    assert v.shape == (8 + 2, 19, 19) and v.dtype == bool
    # the shifts: every (dy, dx) in {-1, 0, 1}^2 but (0, 0), each the pattern moved with zeros coming in (np.roll oracle)
    pad = np.pad(x, 1)
    shifts = {tuple(np.argwhere(np.roll(pad, (dy, dx), (0, 1))[1:-1, 1:-1]).ravel()) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx}
    assert {tuple(np.argwhere(s).ravel()) for s in v[:8]} == shifts
    # a scaling z about the centre (9, 9) moves pixel p to 9 + z (p - 9): (9, 17) -> (9, 13) and (3, 5) -> (6, 7) at
    # z = 0.5; at 1.5 (3, 5) -> (0, 3) and (9, 17) leaves the retina
    assert np.argwhere(v[8]).tolist() == [[6, 7], [9, 9], [9, 13]]
    assert np.argwhere(v[9]).tolist() == [[0, 3], [9, 9]]
    assert deformed_variants(x, 2, []).shape == (24, 19, 19)
    assert deformed_variants(x, 0, []).shape == (0, 19, 19)
