"""FSS-CNN classifier: online learning, bad input, unknown classes, checkpoint round trip, the MNIST loader."""

import gzip
import shutil
import subprocess
import sys

import numpy as np
import pytest

import irobotics
from irobotics.agents.fss_cnn import FSSCNNClassifier
from irobotics.datasets import mnist
from irobotics.datasets.laser_patterns import CLASSES, generate, paper_set
from irobotics.errors import CheckpointError, DataError


@pytest.fixture(scope="module")
def terrain():
    x, y = generate(40, seed=3)
    hx, hy = generate(300, seed=1_000_000)
    return x, y, hx, hy


@pytest.fixture(scope="module")
def trained(terrain):
    x, y, _, _ = terrain
    clf = FSSCNNClassifier(CLASSES, {"theta1": 0.5}, seed=0)
    clf.fit_online(x, y)
    return clf


def test_online_learning_improves_accuracy(terrain):
    x, y, hx, hy = terrain
    clf = FSSCNNClassifier(CLASSES, {"theta1": 0.5}, seed=0)
    assert (clf.predict(hx) == -1).all()  # nothing learned yet
    accs = []
    for lo, hi in ((0, 4), (4, 40)):
        clf.fit_online(x[lo:hi], y[lo:hi])
        accs.append((clf.predict(hx) == hy).mean())
    assert accs[1] > accs[0] + 0.04
    assert accs[1] > 0.5  # well above the 0.25 of chance on four classes
    # every pattern the network was trained on is recalled with its label (top clusters keep their members)
    assert (clf.predict(clf.bank) == clf.stage3.labels[clf.assign]).mean() >= 0.9


def test_recognized_patterns_do_not_train_and_unknown_classes_keep_old_clusters():
    px, py = paper_set()
    clf = FSSCNNClassifier(CLASSES, seed=0)
    clf.learn(px[0], "corner")
    r = clf.learn(px[0], "corner")
    assert r["recognized"] and not r["trained"] and clf.trained == 1
    before = clf.stage3.weights[clf.stage3.active].copy()
    r = clf.learn(px[9], "clear")  # a class never seen: recall fails, training adds a cluster
    assert r["trained"] and r["created"] and clf.stage3.size == 2
    assert clf.predict(px[9]) == CLASSES.index("clear") and clf.predict(px[0]) == CLASSES.index("corner")
    assert clf.stage3.labels[clf.stage3.active].tolist() == [0, 2] and len(before) == 1


def test_bad_input_is_rejected_with_clear_errors(trained):
    with pytest.raises(ValueError, match=r"shape \(19, 19\)"):
        trained.predict(np.zeros((3, 20, 19), bool))
    with pytest.raises(ValueError, match="binary"):
        trained.predict(np.full((19, 19), 0.5))
    with pytest.raises(ValueError, match="known classes"):
        trained.learn(np.zeros((19, 19), bool), "cliff")
    with pytest.raises(ValueError, match="known classes"):
        trained.learn(np.zeros((19, 19), bool), 7)
    with pytest.raises(ValueError, match="one pattern"):
        trained.learn(np.zeros((2, 19, 19), bool), 0)
    from irobotics.agents.fss_cnn.config import FSSCNNConfig
    from irobotics.errors import ConfigError

    with pytest.raises(ConfigError, match=r"vigilance\[1\]"):
        FSSCNNConfig(vigilance=[0.1, 1.2, 0.9])
    with pytest.raises(ConfigError, match="eta"):
        FSSCNNConfig(maxnet_eta_scale=1.0)
    with pytest.raises(ValueError, match="unknown fss_cnn option"):
        FSSCNNClassifier(CLASSES, {"vigilence": [0.1, 0.4, 0.9]})


def test_checkpoint_round_trip_in_a_fresh_process(trained, terrain, tmp_path):
    _, _, hx, hy = terrain
    path = trained.save(tmp_path / "ckpt", experiment="test")
    np.save(tmp_path / "x.npy", hx)
    code = ("import sys, numpy as np, irobotics; c = irobotics.load_checkpoint(sys.argv[1]); "
            "np.save(sys.argv[3], c.predict(np.load(sys.argv[2]))); print(type(c).__name__, c.n_clusters)")
    out = subprocess.run([sys.executable, "-c", code, str(path), str(tmp_path / "x.npy"), str(tmp_path / "p.npy")],
                         capture_output=True, text=True, check=True)
    np.testing.assert_array_equal(np.load(tmp_path / "p.npy"), trained.predict(hx))
    assert out.stdout.split()[0] == "FSSCNNClassifier"
    loaded = irobotics.load_checkpoint(path)
    np.testing.assert_array_equal(loaded.stage1.weights, trained.stage1.weights)  # the clustered features are stored
    np.testing.assert_array_equal(loaded.bank, trained.bank)
    assert loaded.n_clusters == trained.n_clusters and loaded.classes == list(CLASSES)
    # it keeps learning online after loading, without losing what it knew
    r = loaded.learn(hx[0], int(hy[0]))
    assert loaded.stage3.size >= trained.stage3.size - (1 if r.get("pruned") is not None else 0)
    (path / "model.safetensors").write_bytes(b"garbage")
    with pytest.raises(CheckpointError, match="SHA-256"):
        irobotics.load_checkpoint(path)


def test_vendored_mnist_split_and_patterns():
    d = mnist.load_vendored()
    assert d["train_x"].shape == (6000, 19, 19) and d["test_x"].shape == (2000, 19, 19)
    assert d["train_x"].dtype == bool and set(np.unique(d["train_y"])) == set(range(10))
    assert 0.05 < d["train_x"].mean() < 0.4


def test_mnist_errors_on_missing_or_altered_files(tmp_path):
    for name in (mnist.IMAGES, mnist.LABELS, "SHA256SUMS"):
        shutil.copy(mnist.DATA_DIR / name, tmp_path / name)
    mnist.verify_checksums(tmp_path)
    raw = bytearray((tmp_path / mnist.LABELS).read_bytes())
    raw[-1] ^= 1
    (tmp_path / mnist.LABELS).write_bytes(bytes(raw))
    with pytest.raises(DataError, match="SHA-256"):
        mnist.load_vendored(tmp_path)
    (tmp_path / mnist.IMAGES).unlink()
    with pytest.raises(DataError, match="missing"):
        mnist.verify_checksums(tmp_path)


def test_any_idx_pair_plain_or_gz(tmp_path):
    imgs = np.zeros((3, 28, 28), np.uint8)
    imgs[:, 10:18, 13:15] = 255

    def header(magic, shape):
        return bytes([0, 0, 8, magic]) + b"".join(int(s).to_bytes(4, "big") for s in shape)

    (tmp_path / "i.idx").write_bytes(header(3, imgs.shape) + imgs.tobytes())
    with gzip.open(tmp_path / "l.idx.gz", "wb") as f:
        f.write(header(1, (3,)) + bytes([1, 7, 9]))
    x, y = mnist.load_test_pair(tmp_path / "i.idx", tmp_path / "l.idx.gz")
    assert x.shape == (3, 19, 19) and x.any() and list(y) == [1, 7, 9]
    (tmp_path / "short.idx").write_bytes(header(3, (4, 28, 28)) + imgs.tobytes())
    with pytest.raises(DataError, match="truncated"):
        mnist.read_idx(tmp_path / "short.idx")
    (tmp_path / "bad.idx").write_bytes(b"PK\x03\x04" + b"0" * 20)
    with pytest.raises(DataError, match="magic"):
        mnist.read_idx(tmp_path / "bad.idx")
    with pytest.raises(DataError, match="not found"):
        mnist.read_idx(tmp_path / "nope.idx")


def test_training_phase_teaches_the_deformed_variants_and_counts_one_presentation(tmp_path):
    from irobotics.agents.fss_cnn.cnn import center_patterns
    from irobotics.agents.fss_cnn.sos import shift_zero

    px, _ = paper_set()
    corner = center_patterns(px[:1])[0]  # centred already: learn()'s centring leaves it and its shifts comparable
    shifted = [shift_zero(corner, dy, dx) for dy, dx in ((0, 1), (1, 0), (-1, -1))]
    cfg = {"theta1": 0.3, "vigilance": [0.6, 0.4, 0.97], "center": False}
    plain = FSSCNNClassifier(CLASSES, cfg, seed=0)
    aug = FSSCNNClassifier(CLASSES, {**cfg, "augment_shift": 1, "augment_scales": [0.93, 1.07]}, seed=0)
    r_plain, r_aug = plain.learn(corner, "corner"), aug.learn(corner, "corner")
    assert r_plain["variants"] == 0 and 1 <= r_aug["variants"] <= 10
    assert aug.presented == aug.trained == 1  # one presentation, one training phase, whatever the variants
    assert len(aug.bank) == len(aug.assign) == 1 + r_aug["variants"]
    assert (aug.stage3.labels[aug.stage3.active] == 0).all()
    # without the variants a one-pixel shift fails V3 and goes to training; with them it is recognized
    assert not all(plain.learn(s, "corner")["recognized"] for s in shifted)
    assert all(aug.learn(s, "corner")["recognized"] for s in shifted)
    # the variants' clusters survive the checkpoint (its bank holds them) with the augmentation settings
    loaded = FSSCNNClassifier.load(aug.save(tmp_path / "aug", experiment="test"))
    assert loaded.config.augment_scales == [0.93, 1.07] and len(loaded.bank) == len(aug.bank)
    np.testing.assert_array_equal(loaded.scores(shifted), aug.scores(shifted))
    from irobotics.agents.fss_cnn.config import FSSCNNConfig
    from irobotics.errors import ConfigError

    with pytest.raises(ConfigError, match="augment_shift"):
        FSSCNNConfig(augment_shift=3)
    with pytest.raises(ConfigError, match=r"augment_scales\[1\]"):
        FSSCNNConfig(augment_scales=[0.9, 1.0])


def test_active_presentation_asks_for_the_least_certain_pattern(terrain):
    from irobotics.agents.fss_cnn.active import least_certain, present_actively

    _, _, hx, hy = terrain
    pool_x, pool_y = hx[:120], hy[:120]
    clf = FSSCNNClassifier(CLASSES, {"theta1": 0.5}, seed=0)
    steps = list(present_actively(clf, pool_x, pool_y, 12))
    assert [n for n, _, _ in steps] == list(range(1, 13)) and clf.presented == 12
    picked = [i for _, i, _ in steps]
    assert picked[:4] == [int(np.flatnonzero(pool_y == k)[0]) for k in range(4)]  # one of each class first
    assert len(set(picked)) == 12  # never the same pattern twice
    # the next query is the unused pattern whose two best C3 responses are closest (oracle: the scores themselves)
    used = np.zeros(len(pool_x), bool)
    used[picked] = True
    top = np.sort(clf.scores(pool_x), 1)
    margin = np.where(used, np.inf, top[:, -1] - top[:, -2])
    assert least_certain(clf, pool_x, used) == int(np.argmin(margin))
    # active presentation beats the same number of patterns in the pool's order on the rest of the held-out set
    order = FSSCNNClassifier(CLASSES, {"theta1": 0.5}, seed=0)
    order.fit_online(pool_x[:12], pool_y[:12])
    rest_x, rest_y = hx[120:], hy[120:]
    acc_active, acc_order = (clf.predict(rest_x) == rest_y).mean(), (order.predict(rest_x) == rest_y).mean()
    assert acc_active > acc_order
    with pytest.raises(ValueError, match="every pattern"):
        least_certain(clf, pool_x[:3], np.ones(3, bool))
    with pytest.raises(ValueError, match="pool size"):
        list(present_actively(clf, pool_x[:5], pool_y[:5], 6))
    with pytest.raises(ValueError, match="labels has shape"):
        list(present_actively(clf, pool_x[:5], pool_y[:4], 2))


def test_batched_variant_teaching_equals_the_one_by_one_loop(terrain, monkeypatch):
    """Oracle: every variant recalled on its own (features, C3 cells, MAXNET) and taught through the plain
    path, one after another. The batched loop must make the same decisions and end in the same state."""
    from irobotics.agents.fss_cnn.cnn import deformed_variants

    def one_by_one(self, x, y):
        taught = 0
        for v in deformed_variants(x, self.config.augment_shift, self.config.augment_scales):
            if not v.any():
                continue
            feat = self.net.features(v[None])[0]
            winner, match = self._recall_one(feat)
            if winner != y or match < self.stage3.vigilance:
                self._teach_top(v, feat, y)
                taught += 1
        return taught

    x, y, hx, _ = terrain
    cfg = {"theta1": 0.3, "vigilance": [0.6, 0.4, 0.97], "augment_shift": 1, "augment_scales": [0.93, 1.07]}
    batched = FSSCNNClassifier(CLASSES, cfg, seed=0)
    r_batched = batched.fit_online(x[:24], y[:24])
    monkeypatch.setattr(FSSCNNClassifier, "_teach_variants", one_by_one)
    oracle = FSSCNNClassifier(CLASSES, cfg, seed=0)
    r_oracle = oracle.fit_online(x[:24], y[:24])
    assert [r.get("variants") for r in r_batched] == [r.get("variants") for r in r_oracle]
    assert sum(r.get("variants", 0) for r in r_batched) > 24  # the variants were really taught
    np.testing.assert_array_equal(batched.bank, oracle.bank)
    np.testing.assert_array_equal(batched.assign, oracle.assign)
    np.testing.assert_array_equal(batched.stage3.labels, oracle.stage3.labels)
    np.testing.assert_allclose(batched.stage3.weights, oracle.stage3.weights, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(batched.predict(hx), oracle.predict(hx))


def test_winners_are_maxnets_survivors_also_at_near_and_exact_ties():
    """The direct path for clear leaders must give MAXNET's own survivor (oracle: sos.maxnet on every row)."""
    from irobotics.agents.fss_cnn.sos import maxnet

    rng = np.random.default_rng(5)
    c3 = rng.random((3000, 4)).astype(np.float32)
    c3[:500, 1] = c3[:500, 3]  # exact ties: the lower index survives
    c3[500:1000, 2] = c3[500:1000, 0] * np.float32(1 + 1e-7)  # near ties, within float32 rounding
    c3[1000:1200, :2] = 0.0
    clf = FSSCNNClassifier(CLASSES, seed=0)
    eta = clf.config.maxnet_eta_scale / 4
    expected = np.array([maxnet(row, eta, max_iter=1000) for row in c3.astype(np.float64)])
    np.testing.assert_array_equal(clf._winners(c3), expected)
    assert (clf._winners(np.zeros((2, 4), np.float32)) == 0).all()  # nothing responds


def test_cached_match_equals_match_score_on_features_and_on_any_vector(trained, terrain):
    """The vigilance match from the cache, on the active columns for a feature vector and on all columns
    otherwise, against sos.match_score on the stored weights (the oracle)."""
    from irobotics.agents.fss_cnn.sos import match_score

    _, _, hx, _ = terrain
    idx = np.flatnonzero(trained.stage3.active)
    trained._prototypes()
    assert len(trained.net.feature_columns()) < trained.net.feature_dim  # some planes are pruned: two paths
    feat = trained.net.features(trained._prepare(hx[:5]))
    other = np.random.default_rng(0).random((3, trained.net.feature_dim))  # nonzero on the pruned columns too
    for p in np.concatenate([feat, other]):
        np.testing.assert_allclose(trained._cached_match(p, idx), match_score(p, trained.stage3.weights[idx]), atol=2e-6)
