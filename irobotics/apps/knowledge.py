"""The robot's local knowledge base and its retrieval, for the QA bot's "information retrieval" and "related
topics" functions (Wu et al. 2019, Section III-C).

``data/knowledge_base/articles.json`` holds short articles ``{"title", "text", "related": [titles]}``
(provenance in its README; the loader checks ``SHA256SUMS``). :class:`KnowledgeBase` ranks articles for a
keyword query with Okapi BM25 (k1 = 1.5, b = 0.75) over the title (counted three times) and the text;
:meth:`KnowledgeBase.related` gives an article's listed related topics, then its nearest articles by BM25.
"""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from irobotics.checkpoint import repo_path
from irobotics.datasets.checksums import verify_sha256sums
from irobotics.errors import DataError

DEFAULT_DIR = "data/knowledge_base"
STOPWORDS = frozenset((
    "a an the of to in on at for and or but is are was were be been it its this that these those with by from as "
    "what who whom which where when why how do does did can could will would tell me about you your i my we our "
    "please know something anything some any there their they them he she his her us so than then just also"
).split())
_WORD = re.compile(r"[a-z0-9]+")


def words(text: str) -> list[str]:
    """Lower-cased content words (stop words dropped; a trailing plural "s" removed from words of 4+ letters)."""
    out = []
    for w in _WORD.findall(text.lower()):
        if w in STOPWORDS:
            continue
        if len(w) >= 4 and w.endswith("s") and not w.endswith(("ss", "us", "is")):
            w = w[:-1]
        out.append(w)
    return out


@dataclass(frozen=True)
class Article:
    title: str
    text: str
    related: tuple[str, ...] = ()


class KnowledgeBase:
    """BM25 over a list of :class:`Article`."""

    def __init__(self, articles: Sequence[Article], k1: float = 1.5, b: float = 0.75):
        if not articles:
            raise DataError("knowledge base: no articles")
        self.articles = list(articles)
        self.by_title = {a.title.lower(): a for a in self.articles}
        self.k1, self.b = k1, b
        self.docs = [Counter(words(a.title) * 3 + words(a.text)) for a in self.articles]
        self.lengths = [sum(d.values()) for d in self.docs]
        self.avg = sum(self.lengths) / len(self.lengths)
        df = Counter(w for d in self.docs for w in d)
        n = len(self.docs)
        self.idf = {w: math.log(1 + (n - f + 0.5) / (f + 0.5)) for w, f in df.items()}

    @classmethod
    def load(cls, directory: str | Path = DEFAULT_DIR) -> "KnowledgeBase":
        """Read ``articles.json`` after checking ``SHA256SUMS``; a ``DataError`` names a bad file or field."""
        d = repo_path(directory)
        verify_sha256sums(d, "knowledge base")
        path = d / "articles.json"
        try:
            raw = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise DataError(f"{path}: cannot read the knowledge base: {exc}") from exc
        arts = []
        for i, a in enumerate(raw):
            if not isinstance(a, dict) or not isinstance(a.get("title"), str) or not isinstance(a.get("text"), str):
                raise DataError(f"{path}: article {i} needs string fields 'title' and 'text'")
            arts.append(Article(a["title"], a["text"], tuple(a.get("related", ()))))
        return cls(arts)

    @property
    def titles(self) -> list[str]:
        return [a.title for a in self.articles]

    def scores(self, query: Sequence[str] | str) -> list[float]:
        q = words(query if isinstance(query, str) else " ".join(query))
        out = []
        for d, n in zip(self.docs, self.lengths):
            s = 0.0
            for w in q:
                f = d.get(w, 0)
                if f:
                    s += self.idf[w] * f * (self.k1 + 1) / (f + self.k1 * (1 - self.b + self.b * n / self.avg))
            out.append(s)
        return out

    def search(self, query: Sequence[str] | str, k: int = 3) -> list[tuple[Article, float]]:
        """The ``k`` best articles with a positive score, best first (ties: knowledge-base order)."""
        s = self.scores(query)
        order = sorted(range(len(s)), key=lambda i: (-s[i], i))
        return [(self.articles[i], s[i]) for i in order[:k] if s[i] > 0]

    def related(self, title: str, k: int = 4) -> list[str]:
        """Related topic titles of the article ``title``: its listed ones, then its nearest by BM25."""
        art = self.by_title.get(title.lower())
        if art is None:
            return []
        out = [t for t in art.related if t.lower() in self.by_title]
        for other, _ in self.search(art.title + " " + art.text, k=k + len(out) + 1):
            if other.title != art.title and other.title not in out:
                out.append(other.title)
        return out[:k]
