"""SHA-256 verification of vendored data folders (``data/NAME/SHA256SUMS``, ``sha256sum`` format)."""

from __future__ import annotations

from pathlib import Path

from irobotics.checkpoint import sha256_file
from irobotics.errors import DataError


def verify_sha256sums(directory: str | Path, what: str = "data") -> None:
    """Check every file listed in ``directory/SHA256SUMS``; ``DataError`` names a missing or altered one."""
    directory = Path(directory)
    sums = directory / "SHA256SUMS"
    if not sums.is_file():
        raise DataError(f"{sums} is missing: the vendored {what} copy is incomplete (see its README.md)")
    for line in sums.read_text().splitlines():
        if not line.strip():
            continue
        expected, name = line.split(maxsplit=1)
        path = directory / name.strip().lstrip("*")
        if not path.is_file():
            raise DataError(f"{path} is missing (listed in {sums}); restore it from the repository")
        actual = sha256_file(path)
        if actual != expected:
            raise DataError(f"{path} does not match its SHA-256 in {sums} (altered or truncated): "
                            f"expected {expected[:12]}..., got {actual[:12]}...")
