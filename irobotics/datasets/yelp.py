"""Yelp sentiment sentences for text style transfer (Wu et al. 2019, Section IV-B; data of Shen et al. 2017).

* :func:`load_vendored` verifies ``data/yelp/`` against its ``SHA256SUMS`` (a :class:`DataError` names a
  missing or altered file) and returns the ``train`` and ``dev`` splits as :class:`Corpus` objects
  (sentences and style labels, 0 = negative, 1 = positive). Training sentences with more than
  ``max_len`` (15) tokens are dropped, as in the paper; the dev split is kept whole.
* :func:`load_test_files` reads any ``[negative_file, positive_file]`` pair in the same format
  (``data.test_files=[NEG,POS]``); :func:`read_references` reads ``source<TAB>reference`` lines
  (``data.reference_file=PATH``). Neither is checksummed: those files are the user's.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from irobotics.datasets.checksums import verify_sha256sums
from irobotics.errors import DataError

ROOT = Path(__file__).resolve().parents[2]
DATA_DIR = ROOT / "data" / "yelp"
STYLES = ("negative", "positive")  # label 0, label 1 (the ``.0`` / ``.1`` file suffix)
FILES = {"train": ("sentiment.train.0", "sentiment.train.1"), "dev": ("sentiment.dev.0", "sentiment.dev.1")}


@dataclass
class Corpus:
    sentences: list[str]
    labels: list[int]
    source: str = ""

    def __len__(self) -> int:
        return len(self.sentences)

    def of_style(self, label: int) -> list[str]:
        return [s for s, y in zip(self.sentences, self.labels) if y == label]


def verify_checksums(directory: str | Path = DATA_DIR) -> None:
    verify_sha256sums(directory, what="Yelp")


def read_sentences(path: str | Path) -> list[str]:
    """One sentence a line (trailing newline stripped; empty lines kept so line numbers hold)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"sentence file not found: {path}")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise DataError(f"{path} is not UTF-8 text: {exc}") from exc
    return text.splitlines()


def _pair(neg: Path, pos: Path, max_len: int | None) -> Corpus:
    sents, labels = [], []
    for label, path in ((0, neg), (1, pos)):
        for s in read_sentences(path):
            if max_len is not None and len(s.split()) > max_len:
                continue
            sents.append(s.strip())
            labels.append(label)
    return Corpus(sents, labels, f"{neg} + {pos}")


def load_vendored(directory: str | Path = DATA_DIR, max_len: int = 15) -> dict[str, Corpus]:
    """``{"train": Corpus, "dev": Corpus}`` from the checksummed vendored copy."""
    directory = Path(directory)
    verify_checksums(directory)
    return {"train": _pair(directory / FILES["train"][0], directory / FILES["train"][1], max_len),
            "dev": _pair(directory / FILES["dev"][0], directory / FILES["dev"][1], None)}


def load_test_files(files) -> Corpus:
    """``[negative_file, positive_file]`` -> a Corpus (every line kept)."""
    files = list(files)
    if len(files) != 2:
        raise DataError(f"data.test_files needs [negative_file, positive_file], got {files}")
    return _pair(Path(files[0]), Path(files[1]), None)


def read_references(path: str | Path) -> dict[str, list[str]]:
    """``source<TAB>reference`` lines -> {source: [references...]} (a source may have several)."""
    refs: dict[str, list[str]] = {}
    for i, line in enumerate(read_sentences(path), 1):
        if not line.strip():
            continue
        if "\t" not in line:
            raise DataError(f"{path}:{i}: expected 'source<TAB>reference', got {line[:60]!r}")
        src, ref = line.split("\t", 1)
        refs.setdefault(src.strip(), []).append(ref.strip())
    return refs
