"""What the study scripts share with the benchmarks: ``write_result`` and ``parse_sets`` of ``benchmarks/_common.py``
(one copy; a study's result JSON goes to ``benchmarks/results/`` beside the benchmarks')."""

from __future__ import annotations

import importlib.util
from pathlib import Path

_spec = importlib.util.spec_from_file_location("irobotics_benchmarks_common", Path(__file__).resolve().parents[1] / "benchmarks" / "_common.py")
_mod = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_mod)
write_result, parse_sets = _mod.write_result, _mod.parse_sets
