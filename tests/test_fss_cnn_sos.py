"""SOS of the FSS-CNN: eqs. (1)-(3) against hand-computed values, MAXNET, vigilance, pruning (Step 7)."""

import numpy as np
import pytest

from irobotics.agents.fss_cnn.sos import (
    Stage,
    geometric_mean_center,
    hamming_distance_score,
    hamming_scores,
    match_score,
    maxnet,
    maxnet_step,
    normalized_weights,
)

W = np.array([[1, 1, 0, 0], [1, 1, 1, 1], [0, 0, 1, 0]])
X = np.array([1, 1, 0, 0])


def test_eq1_is_n_minus_hamming_distance():
    # HD(w0, x) = 0, HD(w1, x) = 2, HD(w2, x) = 3 -> 4 - HD
    np.testing.assert_array_equal(hamming_distance_score(W, X), [4, 2, 1])


def test_eq3_normalized_weights_by_hand():
    wb = normalized_weights(W, 0.5)
    np.testing.assert_allclose(wb[0], [1 / 2.5, 1 / 2.5, 0, 0])
    np.testing.assert_allclose(wb[1], [1 / 4.5] * 4)
    np.testing.assert_allclose(wb[2], [0, 0, 1 / 1.5, 0])


def test_eq2_scores_by_hand_and_the_purpose_of_epsilon():
    # x = 1100: w0 (exactly x) scores 2/2.5 = 0.8; w1 (all ones, a superset) 2/4.5 = 0.444; w2 0.
    np.testing.assert_allclose(hamming_scores(W, X, 0.5), [0.8, 2 / 4.5, 0.0])
    # the denser superset template does not win, which is what eq. (3) is for; without
    # normalization (plain overlap) the two would tie at 2
    assert int(np.argmax(hamming_scores(W, X))) == 0
    assert (W @ X)[0] == (W @ X)[1] == 2
    with pytest.raises(ValueError, match="epsilon"):
        normalized_weights(W, 0.0)


def test_maxnet_converges_to_the_maximum():
    rng = np.random.default_rng(1)
    for p in (2, 3, 7, 30):
        y = rng.random((200, p))
        np.testing.assert_array_equal(maxnet(y, 0.99 / p), y.argmax(1))
    w, iters = maxnet(np.array([0.5, 0.7, 0.65]), 0.3, return_iterations=True)
    assert w == 1 and iters >= 1
    # hand-computed first update with eta = 0.3: y_i - 0.3 * (sum of the others)
    np.testing.assert_allclose(maxnet_step(np.array([0.5, 0.7, 0.65]), 0.3), [0.5 - 0.3 * 1.35, 0.7 - 0.3 * 1.15, 0.65 - 0.3 * 1.2])


def test_maxnet_eta_bound():
    with pytest.raises(ValueError, match="1/p"):
        maxnet(np.array([0.1, 0.2, 0.3]), 1 / 3)
    with pytest.raises(ValueError, match="1/p"):
        maxnet(np.array([0.1, 0.2]), 0.0)
    # why the bound: with eta above it one update can silence every node at once
    assert not (maxnet_step(np.array([1.0, 0.9, 0.8]), 0.9) > 0).any()
    with pytest.raises(ValueError, match=">= 0"):
        maxnet(np.array([-0.1, 0.2]), 0.1)


def test_match_score_and_geometric_mean_centring():
    h = np.zeros((5, 5))
    h[2, :] = 1
    v = np.zeros((5, 5))
    v[:, 2] = 1
    assert match_score(h.ravel(), h.ravel()[None])[0] == pytest.approx(1.0)
    assert match_score(h.ravel(), v.ravel()[None])[0] == pytest.approx(0.0, abs=1e-12)  # perpendicular lines through one pixel
    off = np.zeros((5, 5))
    off[0, 0:3] = 1
    c = geometric_mean_center(off)
    ys, xs = np.nonzero(c)
    assert ys.mean() == 2 and xs.mean() == 2 and c.sum() == 3


def test_vigilance_creates_new_neurons():
    a = np.array([1, 1, 1, 0, 0, 0, 0, 0], float)
    b = np.array([1, 1, 0, 1, 0, 0, 0, 0], float)  # corr(a, b) = 0.4667
    c = np.array([0, 0, 0, 0, 0, 1, 1, 1], float)  # corr(a, c) < 0
    coarse, fine = Stage(8, 0.4), Stage(8, 0.5)
    for st in (coarse, fine):
        assert st.present(a).created
    assert not coarse.present(b).created and coarse.size == 1  # 0.467 >= 0.4: merged
    assert fine.present(b).created and fine.size == 2  # 0.467 < 0.5: new neuron
    assert coarse.present(c).created and coarse.size == 2
    np.testing.assert_allclose(coarse.weights[0], (a + b) / 2)  # the winner's weights: the mean of its members
    with pytest.raises(ValueError, match="vigilance"):
        Stage(8, 0.0)
    with pytest.raises(ValueError, match="vigilance"):
        Stage(8, 1.5)


def test_labelled_stage_only_matches_its_own_label():
    st = Stage(4, 0.9, labelled=True)
    x = np.array([1, 0, 1, 0], float)
    assert st.present(x, label=0).created
    assert st.present(x, label=1).created  # identical pattern, other label: its own neuron
    assert not st.present(x, label=1).created


def test_pruning_probabilities_follow_step_7():
    class Never:  # rnd() that never exceeds Pr: nothing is pruned, so the decay can be followed
        def random(self):
            return 0.0

    st = Stage(6, 0.3, prune_eta=0.2, prune_min=0.1, rng=Never())
    p1 = np.array([1, 1, 1, 0, 0, 0], float)
    p2 = np.array([1, 1, 0, 1, 0, 0], float)  # corr(p1, p2) = 1/3
    st.present(p1)
    st = _force_second(st, p2)
    pr = [1.0]
    for _ in range(4):  # p1 activates both neurons; neuron 0 wins, neuron 1 decays
        r = st.present(p1)
        assert r.activated == 2 and r.index == 0 and r.pruned is None
        pr.append(pr[-1] - 0.2 * (pr[-1] - 0.1))
        assert st.pr[1] == pytest.approx(pr[-1])
    assert st.pr[0] == 1.0

    class Always:  # rnd() = 0.999 > Pr: the co-activated neuron is deactivated and merged into the winner
        def random(self):
            return 0.999

    st.rng = Always()
    counts = st.counts.sum()
    r = st.present(p1)
    assert r.pruned == 1 and not st.active[1] and st.size == 1 and st.counts.sum() == counts + 1


def _force_second(st, p):
    st.vigilance = 0.99
    assert st.present(p).created
    st.vigilance = 0.3
    return st
