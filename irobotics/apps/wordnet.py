"""Word meanings for the QA bot's information retrieval and related topics (Wu et al. 2019, Section III-C): a small
reader of the WordNet 3.0 database files.

WordNet 3.0 (Princeton University, WordNet 3.0 licence: use, copy, modify and distribute, with its copyright
notice) is installed by Debian's ``wordnet-base`` under ``/usr/share/wordnet`` (``make system-deps``); nothing is
downloaded at run time. The files are the ones the WordNet format documents (``wndb(5WN)``): ``index.POS`` maps a
lemma to its synset offsets, most frequent sense first; ``data.POS`` holds, at each offset, the synset's words, its
pointers (hypernym ``@``, instance hypernym ``@i``, hyponym ``~``, similar to ``&``, ...) and its gloss; ``POS.exc``
lists irregular forms. :meth:`WordNet.morphy` is WordNet's own base-form rule (exceptions, then the detachment
suffixes of ``morphy(7WN)``). Files are read lazily, once, and kept in memory (about 25 MB).
"""

from __future__ import annotations

import logging
import os
import threading
from dataclasses import dataclass
from pathlib import Path

from irobotics.errors import DataError

log = logging.getLogger(__name__)

DEFAULT_ROOT = "/usr/share/wordnet"
POS_FILES = {"n": "noun", "v": "verb", "a": "adj", "r": "adv"}
POS_NAMES = {"n": "noun", "v": "verb", "a": "adjective", "s": "adjective", "r": "adverb"}
# morphy(7WN): detachment rules per part of speech
SUFFIXES = {
    "n": (("s", ""), ("ses", "s"), ("xes", "x"), ("zes", "z"), ("ches", "ch"), ("shes", "sh"), ("men", "man"), ("ies", "y")),
    "v": (("s", ""), ("ies", "y"), ("es", "e"), ("es", ""), ("ed", "e"), ("ed", ""), ("ing", "e"), ("ing", "")),
    "a": (("er", ""), ("est", ""), ("er", "e"), ("est", "e")),
    "r": (),
}


@dataclass(frozen=True)
class Synset:
    """One WordNet synset: ``offset`` and ``pos`` identify it; ``pointers`` are ``(symbol, offset, pos)``."""

    offset: int
    pos: str  # n v a s r
    lexname: int
    lemmas: tuple[str, ...]
    pointers: tuple[tuple[str, int, str], ...]
    gloss: str

    @property
    def name(self) -> str:
        return self.lemmas[0].replace("_", " ")

    @property
    def definition(self) -> str:
        """The gloss without its quoted examples."""
        return self.gloss.split('; "')[0].split(' "')[0].strip().rstrip(";").strip()

    @property
    def examples(self) -> list[str]:
        return [p.strip().strip('"') for p in self.gloss.split(";")[1:] if p.strip().startswith('"')]

    @property
    def is_instance(self) -> bool:
        return any(sym == "@i" for sym, _, _ in self.pointers)


def _pos_file(pos: str) -> str:
    return POS_FILES["a" if pos == "s" else pos]


class WordNet:
    """The WordNet database under ``root`` (default ``/usr/share/wordnet``); a ``DataError`` when it is missing."""

    def __init__(self, root: str | os.PathLike = DEFAULT_ROOT):
        self.root = Path(root)
        if not (self.root / "index.noun").is_file():
            raise DataError(f"WordNet: no database at {self.root} (install Debian's wordnet-base: make system-deps)")
        self._index: dict[str, dict[str, tuple[int, ...]]] = {}
        self._data: dict[str, bytes] = {}
        self._exc: dict[str, dict[str, tuple[str, ...]]] = {}
        self._cache: dict[tuple[str, int], Synset] = {}
        self._lock = threading.Lock()

    # -- files ------------------------------------------------------------------------------------------
    def _load(self, pos: str) -> None:
        name = _pos_file(pos)
        with self._lock:
            if name in self._index:
                return
            index: dict[str, tuple[int, ...]] = {}
            try:
                with open(self.root / f"index.{name}", encoding="utf-8") as f:
                    for line in f:
                        if line.startswith(" "):
                            continue  # the licence header
                        parts = line.split()
                        p_cnt = int(parts[3])
                        index[parts[0]] = tuple(int(o) for o in parts[6 + p_cnt:])
                exc: dict[str, tuple[str, ...]] = {}
                with open(self.root / f"{name}.exc", encoding="utf-8") as f:
                    for line in f:
                        parts = line.split()
                        if len(parts) >= 2:
                            exc[parts[0]] = tuple(parts[1:])
                data = (self.root / f"data.{name}").read_bytes()
            except (OSError, ValueError, IndexError) as exc_:
                raise DataError(f"WordNet: cannot read {self.root}/*.{name}: {exc_}") from exc_
            self._exc[name], self._data[name], self._index[name] = exc, data, index

    def index(self, pos: str) -> dict[str, tuple[int, ...]]:
        self._load(pos)
        return self._index[_pos_file(pos)]

    def synset(self, pos: str, offset: int) -> Synset:
        """The synset at ``offset`` of the ``pos`` data file."""
        key = (_pos_file(pos), offset)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        self._load(pos)
        data = self._data[key[0]]
        end = data.find(b"\n", offset)
        line = data[offset:end].decode("utf-8")
        head, _, gloss = line.partition(" | ")
        f = head.split()
        if int(f[0]) != offset:
            raise DataError(f"WordNet: data.{key[0]} has no synset at offset {offset}")
        n = int(f[3], 16)
        lemmas = tuple(f[4 + 2 * i].split("(")[0] for i in range(n))
        i = 4 + 2 * n
        p_cnt = int(f[i])
        ptrs = tuple((f[i + 1 + 4 * k], int(f[i + 2 + 4 * k]), f[i + 3 + 4 * k]) for k in range(p_cnt))
        s = Synset(offset, f[2], int(f[1]), lemmas, ptrs, gloss.strip())
        self._cache[key] = s
        return s

    # -- words ------------------------------------------------------------------------------------------
    def morphy(self, word: str, pos: str) -> list[str]:
        """Base forms of ``word`` as ``pos`` that WordNet has (the word itself first when it is one)."""
        w = word.strip().lower().replace(" ", "_").replace("-", "_")
        idx = self.index(pos)
        out = [w] if w in idx else []
        out += [b for b in self._exc[_pos_file(pos)].get(w, ()) if b in idx and b not in out]
        for old, new in SUFFIXES["a" if pos == "s" else pos]:
            if w.endswith(old) and len(w) > len(old) + 1:
                b = w[: len(w) - len(old)] + new
                if b in idx and b not in out:
                    out.append(b)
        return out

    def synsets(self, word: str, pos: str | None = None) -> list[Synset]:
        """The synsets of ``word`` (any inflected form), most frequent sense first, nouns before verbs, adjectives
        and adverbs unless ``pos`` picks one of ``n v a r``."""
        out: list[Synset] = []
        seen = set()
        for p in (pos,) if pos else ("n", "v", "a", "r"):
            for base in self.morphy(word, p):
                for off in self.index(p)[base]:
                    s = self.synset(p, off)
                    if (s.pos, off) not in seen:
                        seen.add((s.pos, off))
                        out.append(s)
        return out

    def is_word(self, word: str) -> bool:
        return any(self.morphy(word, p) for p in ("n", "v", "a", "r"))

    def is_common_word(self, word: str) -> bool:
        """Whether ``word`` has a WordNet sense that is not a named instance (a city, a person...): "nice",
        "reading" and "bath" are common words, "nairobi" is not."""
        return any(not s.is_instance for s in self.synsets(word))

    def related(self, s: Synset, symbols: tuple[str, ...]) -> list[Synset]:
        """The synsets that ``s`` points to with one of ``symbols`` (e.g. ``("@", "@i")`` for its hypernyms)."""
        return [self.synset(p, off) for sym, off, p in s.pointers if sym in symbols]

    def hypernyms(self, s: Synset) -> list[Synset]:
        return self.related(s, ("@", "@i"))

    def hyponyms(self, s: Synset) -> list[Synset]:
        return self.related(s, ("~", "~i"))


_DEFAULT: WordNet | None = None
_DEFAULT_LOCK = threading.Lock()


def default_wordnet() -> WordNet | None:
    """The installed WordNet (shared, loaded on first use), or None with a warning when it is not installed."""
    global _DEFAULT
    with _DEFAULT_LOCK:
        if _DEFAULT is None:
            try:
                _DEFAULT = WordNet(os.environ.get("IROBOTICS_WORDNET", DEFAULT_ROOT))
            except DataError as exc:
                log.warning("%s; word meanings are not available", exc)
                return None
        return _DEFAULT
