"""Package ``__init__`` files that hand their names on lazily (PEP 562), so that importing a light submodule
(a config schema, say) does not import the package's heavy ones (torch, numba, MuJoCo).

    __getattr__, __dir__ = lazy_exports(__name__, {"ESKF": ".eskf", "PaperEKF": ".paper_ekf"})

``package.ESKF`` imports ``package.eskf`` on first use and caches the name in the package.
"""

from __future__ import annotations

import importlib
import sys
from typing import Callable, Mapping


def lazy_exports(package: str, exports: Mapping[str, str]) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package``: each name of ``exports`` comes from its (relative) module."""
    exports = dict(exports)

    def __getattr__(name: str) -> object:
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name], package), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__
