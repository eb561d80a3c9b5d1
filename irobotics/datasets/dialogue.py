"""Chit-chat dialogue pairs for the social robot's seq2seq conversation model (Wu et al. 2019, Section III-C:
"chatting" runs a sequence-to-sequence model with attention, their ref. [43]).

The data is the English part of ``chatterbot-corpus`` (BSD-3-Clause), vendored unchanged under
``data/dialogue/english/`` with ``SHA256SUMS`` (:func:`load_pairs` verifies it; a :class:`DataError` names a
missing or altered file). Every conversation ``[u_0, u_1, ..., u_n]`` gives the pairs ``(u_i, u_{i+1})``.

* :func:`tokenize`: lower-case words, numbers and contractions (``don't``), each punctuation mark its own token.
* Pairs whose prompt or reply spans several lines (the code listings of ``coding.yml``) or has more than
  ``max_tokens`` tokens are dropped; identical (prompt, reply) pairs are kept once.
* **Split rule** (:func:`split_of`): the first 8 hex digits of ``sha256(normalised prompt)`` modulo 10 -- 0: test,
  1: dev, 2-9: train. The rule depends on the prompt alone, so every reply of one prompt lies in one split:
  no test prompt is ever seen in training, and a prompt with several replies has them all as references.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from pathlib import Path

from irobotics.datasets.checksums import verify_sha256sums
from irobotics.errors import DataError, check

ROOT = Path(__file__).resolve().parents[2]
DATA_DIR = ROOT / "data" / "dialogue"
SPLITS = ("train", "dev", "test")
_TOKEN = re.compile(r"[a-z0-9]+(?:'[a-z]+)?|[^\sa-z0-9]")


@dataclass
class DialogueDataConfig:
    """``configs/dataset/dialogue.yaml``: the chatterbot-corpus English pairs (placed at ``cfg.data``)."""

    name: str = "dialogue"
    directory: str = "data/dialogue"  # the vendored copy (checked against its SHA256SUMS)
    max_tokens: int = 30  # pairs with a longer prompt or reply are dropped (and inference input is truncated to this)
    min_count: int = 1  # training words seen fewer times map to <unk>

    def __post_init__(self) -> None:
        check(2 <= self.max_tokens <= 200, "data.max_tokens", f"must be in 2..200, got {self.max_tokens}")
        check(self.min_count >= 1, "data.min_count", f"must be >= 1, got {self.min_count}")


@dataclass(frozen=True)
class Pair:
    prompt: str
    reply: str
    topic: str  # the corpus file it comes from (``greetings``, ``emotion``, ...)


def tokenize(text: str, max_tokens: int | None = None) -> list[str]:
    """Lower-case word / number / contraction tokens and one token per punctuation mark."""
    if not isinstance(text, str):
        raise TypeError(f"utterances must be str, got {type(text).__name__}")
    text = text.lower().replace("\u2019", "'").replace("\u2018", "'")
    toks = _TOKEN.findall(text)
    return toks[:max_tokens] if max_tokens is not None else toks


def normalise(text: str) -> str:
    return " ".join(tokenize(text))


def split_of(prompt: str) -> str:
    """``"train"``, ``"dev"`` or ``"test"`` by the fixed rule of the module docstring."""
    b = int(hashlib.sha256(normalise(prompt).encode("utf-8")).hexdigest()[:8], 16) % 10
    return "test" if b == 0 else "dev" if b == 1 else "train"


def _read_yaml(path: Path) -> list:
    import yaml

    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise DataError(f"{path}: not a readable chatterbot YAML file: {exc}") from exc
    convs = doc.get("conversations") if isinstance(doc, dict) else None
    if not isinstance(convs, list):
        raise DataError(f"{path}: no 'conversations' list")
    return convs


def _ok(u) -> bool:
    return isinstance(u, str) and u.strip() != "" and "\n" not in u.strip()


def read_pairs(directory: str | Path = DATA_DIR, max_tokens: int = 30, verify: bool = True) -> list[Pair]:
    """Every kept (prompt, reply) pair of the corpus in file order (duplicates removed)."""
    directory = Path(directory)
    if verify:
        verify_sha256sums(directory, what="chatterbot-corpus")
    files = sorted((directory / "english").glob("*.yml"))
    if not files:
        raise DataError(f"{directory / 'english'}: no corpus files (see {directory / 'README.md'})")
    seen, out = set(), []
    for f in files:
        for conv in _read_yaml(f):
            if not isinstance(conv, list):
                continue
            for a, b in zip(conv, conv[1:]):
                if not (_ok(a) and _ok(b)):
                    continue
                a, b = " ".join(a.split()), " ".join(b.split())
                if len(tokenize(a)) > max_tokens or len(tokenize(b)) > max_tokens:
                    continue
                key = (normalise(a), normalise(b))
                if key in seen:
                    continue
                seen.add(key)
                out.append(Pair(a, b, f.stem))
    return out


def load_pairs(directory: str | Path = DATA_DIR, max_tokens: int = 30) -> dict[str, list[Pair]]:
    """``{"train": [...], "dev": [...], "test": [...]}`` of the checksummed vendored corpus."""
    out: dict[str, list[Pair]] = {s: [] for s in SPLITS}
    for p in read_pairs(directory, max_tokens):
        out[split_of(p.prompt)].append(p)
    return out


def grouped(pairs: list[Pair]) -> tuple[list[str], list[list[str]]]:
    """Distinct prompts (first-seen order) and, for each, all its replies (the references of that prompt)."""
    refs: dict[str, list[str]] = {}
    first: dict[str, str] = {}
    for p in pairs:
        k = normalise(p.prompt)
        first.setdefault(k, p.prompt)
        refs.setdefault(k, []).append(p.reply)
    return [first[k] for k in refs], list(refs.values())
