"""Study: other classifiers for the person's emotion, on the dev utterances only (corpus_dev + robot_dev).

    python studies/person_emotion_classifiers.py

The published reader (`checkpoints/person_emotion`: softmax regression on the MiniLM vector and the four VADER scores,
square-root class weights, AdamW; dev 0.832) against scikit-learn's logistic regression over C and class balance, and
a one-hidden-layer MLP, on the same features and training utterances; prints each dev accuracy (docs/social_robot.md).
"""

from __future__ import annotations

import logging
import warnings
from pathlib import Path

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.neural_network import MLPClassifier

from irobotics.agents.chitchat.emotion import features
from irobotics.agents.chitchat.encoder import SentenceEncoder
from irobotics.tasks.person_emotion import DEV_SETS, TRAIN_SETS, _read

log = logging.getLogger("person_emotion_classifiers")


def main() -> None:
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    warnings.filterwarnings("ignore")
    enc, d = SentenceEncoder.shared(), Path("data/emotion")
    tx, ty = _read(d, TRAIN_SETS)
    dx, dy = _read(d, DEV_SETS)
    x, dev = features(tx, enc), features(dx, enc)
    freq = np.bincount(ty)
    for balance in (0.0, 0.5, 1.0):
        w = (freq.sum() / freq) ** balance
        for c in (0.3, 1, 3, 10, 30):
            m = LogisticRegression(C=c, max_iter=3000, class_weight={i: w[i] / w.mean() for i in range(3)}).fit(x, ty)
            log.info("logistic regression, balance %.1f, C %g: dev %.4f", balance, c, (m.predict(dev) == dy).mean())
    for hidden in (64, 256):
        for alpha in (1e-3, 1e-2):
            m = MLPClassifier((hidden,), alpha=alpha, max_iter=300, early_stopping=True, random_state=0).fit(x, ty)
            log.info("MLP %d, alpha %g: dev %.4f", hidden, alpha, (m.predict(dev) == dy).mean())


if __name__ == "__main__":
    main()
