"""What every benchmark script shares: writing its result JSON into benchmarks/results/."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def write_result(path: str | Path, result: dict[str, Any]) -> Path:
    """Write ``result`` as indented JSON to ``path`` (folders created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=2) + "\n")
    return path


def parse_sets(pairs: list[str] | None) -> dict[str, Any]:
    """``["KEY=VALUE", ...]`` (a ``--set`` option) to a dict, each VALUE read as YAML (``false``, ``1.0``, ``[1, 2]``)."""
    import yaml

    out = {}
    for p in pairs or []:
        key, sep, value = p.partition("=")
        if not sep or not key:
            raise SystemExit(f"--set: expected KEY=VALUE, got {p!r}")
        out[key] = yaml.safe_load(value)
    return out
