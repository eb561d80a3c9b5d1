"""JSON-lines files of records (the evaluation sets of the QA bot and of the robot's memory)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable

from irobotics.checkpoint import repo_path
from irobotics.errors import DataError


def read_jsonl(path: str | Path, required: Iterable[str]) -> list[dict]:
    """The records of a JSON-lines file; a ``DataError`` names the line that is not a record with ``required``."""
    p = repo_path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise DataError(f"{p}: cannot read it: {exc}") from exc
    out = []
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            raise DataError(f"{p}:{n}: not JSON: {exc}") from exc
        missing = [k for k in required if k not in rec] if isinstance(rec, dict) else list(required)
        if missing:
            raise DataError(f"{p}:{n}: missing field(s) {missing}")
        out.append(rec)
    return out
