"""The Chit-Chat Challenge conversations (BYU PCC lab, ``chitchat-dataset`` 0.9.0 on PyPI, MIT): the casual
dialogue data of the social robot's chit-chat (Wu et al. 2019, Section III-C; their future work, "a better
dialogue dataset", line 1237 of the issue's text).

The wheel ships one JSON file, ``chitchat_dataset/dataset.json``: 7,168 conversations between two people, each
a list of *messages* (a run of one sender's lines). :func:`load_conversations` reads the installed file, checks
its SHA-256 (:data:`SHA256`; a :class:`DataError` names a missing or altered file) and gives each conversation
as a list of turns, a turn being one sender's lines joined by a space.

* **Split rule** (:func:`split_of`): the first 8 hex digits of ``sha256(conversation id)`` modulo 20 -- 0: test,
  1: dev, 2-19: train. Whole conversations fall in one split, so no test context or reply is seen in training.
* :func:`pairs`: every turn ``t_i`` (``i >= 1``) of a conversation with its context (up to ``context`` turns
  before it) is an example ``(context, reply)``; turns longer than ``max_words`` words are left out as replies
  (they are still context).
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass
from functools import lru_cache
from importlib.util import find_spec
from pathlib import Path

from irobotics.checkpoint import sha256_file
from irobotics.errors import DataError, check

SHA256 = "d2a5d0bf6acf354fef51f3af39cbece2220d3b8f6086b658c3d335105798312a"
SPLITS = ("train", "dev", "test")
_SPACE = re.compile(r"\s+")


@dataclass
class ChitChatCorpusConfig:
    """``configs/dataset/chitchat_corpus.yaml`` (placed at ``cfg.data``): the Chit-Chat Challenge conversations."""

    name: str = "chitchat_corpus"
    context: int = 2  # turns of context per example
    max_words: int = 40  # longer turns are not used as replies
    max_tokens: int = 30  # the seq2seq model's prompt and reply tokens
    min_count: int = 3  # the seq2seq model's words seen fewer times map to <unk>
    dev_pairs: int = 1000  # dev pairs scored during the seq2seq model's training (model selection)
    emotion_dir: str = "data/emotion"  # the annotated utterances of the person-emotion reader
    cache_dir: str = "runs/.cache"  # sentence embeddings of the corpus (a pure function of the texts), reused by later runs
    eval_dir: str = "data/chat_eval"  # prompts written for the evaluation, and their ratings
    eval_split: str = "test"  # test (held out) or dev (for tuning)
    ratings: str = "data/chat_eval/ratings.jsonl"
    max_prompts: int = 0  # evaluate the first N prompts and the first N recall checks only (0: all)
    selection_pairs: int = 1000  # held-out pairs of the hits@1 figure
    topic_pairs: int = 300  # held-out pairs that calibrate and check the on-topic judge (0: no on-topic figure)

    def __post_init__(self) -> None:
        check(1 <= self.context <= 10, "data.context", f"must be in 1..10, got {self.context}")
        check(2 <= self.max_words <= 200, "data.max_words", f"must be in 2..200, got {self.max_words}")
        check(2 <= self.max_tokens <= 200, "data.max_tokens", f"must be in 2..200, got {self.max_tokens}")
        check(self.min_count >= 1, "data.min_count", f"must be >= 1, got {self.min_count}")
        check(self.dev_pairs >= 1, "data.dev_pairs", f"must be >= 1, got {self.dev_pairs}")
        check(self.eval_split in ("dev", "test"), "data.eval_split", f"must be dev or test, got {self.eval_split!r}")
        check(self.max_prompts >= 0, "data.max_prompts", f"must be >= 0, got {self.max_prompts}")
        check(self.selection_pairs >= 1, "data.selection_pairs", f"must be >= 1, got {self.selection_pairs}")
        check(self.topic_pairs >= 0, "data.topic_pairs", f"must be >= 0, got {self.topic_pairs}")


@dataclass(frozen=True)
class Example:
    """One reply of a conversation and the turns before it (oldest first)."""

    conversation: str
    index: int  # the reply's turn index in its conversation
    context: tuple[str, ...]
    reply: str
    parts: int = 1  # messages the reply's turn joins (a single message is a cleaner reply to serve)


def dataset_path() -> Path:
    spec = find_spec("chitchat_dataset")
    if spec is None or not spec.origin:
        raise DataError("chitchat_dataset is not installed: run make setup (pip install chitchat-dataset==0.9.0)")
    return Path(spec.origin).parent / "dataset.json"


def split_of(conversation_id: str) -> str:
    """``"train"``, ``"dev"`` or ``"test"`` by the fixed rule of the module docstring."""
    b = int(hashlib.sha256(conversation_id.encode("utf-8")).hexdigest()[:8], 16) % 20
    return "test" if b == 0 else "dev" if b == 1 else "train"


def clean(text: str) -> str:
    return _SPACE.sub(" ", str(text)).strip()


@lru_cache(maxsize=2)
def _load(path: str) -> dict[str, tuple[tuple[str, int], ...]]:
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p} is missing: reinstall chitchat-dataset==0.9.0 (make setup)")
    digest = sha256_file(p)
    if digest != SHA256:
        raise DataError(f"{p} does not match its SHA-256 (altered or another version): expected {SHA256[:12]}..., got {digest[:12]}...")
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DataError(f"{p}: not readable JSON: {exc}") from exc
    out: dict[str, tuple[tuple[str, int], ...]] = {}
    for cid in sorted(raw):
        turns = []
        for message in raw[cid].get("messages", []):
            lines = [clean(u.get("text", "")) for u in message]
            text = clean(" ".join(lines))
            if text:
                turns.append((text, sum(1 for x in lines if x)))
        if len(turns) >= 2:
            out[cid] = tuple(turns)
    return out


def load_conversations(split: str | None = None, path: str | Path | None = None) -> dict[str, tuple[str, ...]]:
    """``{conversation id: (turn, ...)}`` of one split (``None``: all), in a fixed order."""
    if split is not None and split not in SPLITS:
        raise DataError(f"split: unknown split {split!r}; expected one of {list(SPLITS)}")
    convs = _load(str(path or dataset_path()))
    return {k: tuple(t for t, _ in v) for k, v in convs.items() if split is None or split_of(k) == split}


def pairs(split: str, context: int = 2, max_words: int = 40, path: str | Path | None = None) -> list[Example]:
    """The ``(context, reply)`` examples of ``split`` (see the module docstring)."""
    if split not in SPLITS:
        raise DataError(f"split: unknown split {split!r}; expected one of {list(SPLITS)}")
    out = []
    for cid, turns in _load(str(path or dataset_path())).items():
        if split_of(cid) != split:
            continue
        texts = [t for t, _ in turns]
        for i in range(1, len(turns)):
            if len(texts[i].split()) <= max_words:
                out.append(Example(cid, i, tuple(texts[max(0, i - context):i]), texts[i], turns[i][1]))
    return out
