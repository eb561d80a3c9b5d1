"""Checkpoints: ``model.safetensors`` (weights only), ``config.yaml``, ``meta.json``.

* Writes are atomic: everything goes to a sibling temporary folder, which then replaces the target
  with ``os.replace`` (a reader sees the old checkpoint or the new one, never half of one).
* ``meta.json`` records the format version, the loader ``kind``, experiment, step, metrics, package
  versions, git commit and the SHA-256 of every file; loading verifies them, so a truncated or
  tampered file fails with :class:`CheckpointError` naming the file.
* Loading never unpickles: safetensors for tensors, ``yaml.safe_load`` and ``json`` for the rest.

``irobotics.load_checkpoint(path)`` (:mod:`irobotics.agents.loading`) looks up ``meta["kind"]`` and
returns the ready object (a policy, a classifier, a translator...).
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import yaml

from irobotics.errors import CheckpointError

if TYPE_CHECKING:  # torch is imported where tensors are handled, so that hashing a data file does not load it
    import torch

FORMAT = "irobotics-checkpoint"
FORMAT_VERSION = 1
WEIGHTS, CONFIG, META = "model.safetensors", "config.yaml", "meta.json"

@dataclass
class Checkpoint:
    """The validated contents of a checkpoint directory."""

    path: Path
    tensors: dict[str, torch.Tensor]
    config: dict[str, Any]
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def kind(self) -> str:
        return self.meta["kind"]


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def package_versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for name in ("irobotics", "torch", "torchrl", "tensordict", "stable-baselines3", "gymnasium", "numpy",
                 "mujoco", "hydra-core", "safetensors", "lerobot"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            pass
    return out


def git_commit() -> str | None:
    try:
        root = Path(__file__).resolve().parent.parent
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=5)
        return out.stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        return None


def _atomic_replace_dir(tmp: Path, target: Path) -> None:
    """Swap ``tmp`` into ``target``; an existing ``target`` is moved aside first, then deleted. A kill between
    the two renames leaves ``.NAME.old-PID`` and no ``target``: :func:`recover_dir` puts it back."""
    old = None
    if target.exists():
        old = target.with_name(f".{target.name}.old-{os.getpid()}")
        if old.exists():
            shutil.rmtree(old)
        os.replace(target, old)
    os.replace(tmp, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def recover_dir(target: Path) -> None:
    """Repair what a killed :func:`write_dir_atomically` left next to ``target``: when ``target`` is missing,
    the newest complete ``.NAME.old-PID`` copy becomes ``target`` again; then every leftover ``.old-*`` and
    ``.tmp-*`` folder of ``target`` is deleted (a ``.tmp-*`` folder is never trusted: it may be half written)."""
    target = Path(target)
    if not target.parent.is_dir():
        return
    olds = sorted(target.parent.glob(f".{target.name}.old-*"), key=lambda p: p.stat().st_mtime, reverse=True)
    if not target.exists() and olds:
        os.replace(olds.pop(0), target)
    for left in [*olds, *target.parent.glob(f".{target.name}.tmp-*")]:
        shutil.rmtree(left, ignore_errors=True)


def write_dir_atomically(target: Path, files: Mapping[str, bytes | Path | callable]) -> None:
    """Write a directory of files all at once. Values: bytes, or a callable ``f(path)`` that writes. The folder
    and its files get the usual permissions of the user's umask (readable by the group), not ``mkdtemp``'s 0700."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    recover_dir(target)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.chmod(tmp, 0o777 & ~umask)
        for name, content in files.items():
            dest = tmp / name
            if isinstance(content, bytes):
                dest.write_bytes(content)
            else:
                content(dest)
            os.chmod(dest, 0o666 & ~umask)
            with open(dest, "rb") as f:
                os.fsync(f.fileno())
        _atomic_replace_dir(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def check_finite(tensors: Mapping[str, torch.Tensor], where: str) -> None:
    """Raise :class:`CheckpointError` naming the first floating tensor with a NaN or an infinity."""
    import torch

    for name, t in tensors.items():
        if t.is_floating_point() and not bool(torch.isfinite(t).all()):
            raise CheckpointError(f"{where}: tensor {name!r} holds non-finite values (NaN or inf): diverged weights are refused")


def save_checkpoint(
    directory: str | Path,
    tensors: Mapping[str, torch.Tensor],
    config: Mapping[str, Any],
    *,
    kind: str,
    experiment: str,
    step: int,
    metrics: Mapping[str, Any] | None = None,
    extra_meta: Mapping[str, Any] | None = None,
) -> Path:
    """Save weights + config + meta atomically into ``directory``; return it."""
    from safetensors.torch import save_file

    if not isinstance(kind, str) or not kind:
        raise CheckpointError(f"checkpoint kind must be a non-empty string, got {kind!r}")
    directory = Path(directory)
    flat = {k: v.detach().cpu().contiguous() for k, v in tensors.items()}
    check_finite(flat, f"save {directory}")
    cfg_bytes = yaml.safe_dump(_plain(config), sort_keys=False).encode()

    def write_weights(path: Path) -> None:
        save_file(flat, str(path), metadata={"format": FORMAT, "kind": kind})

    def write_meta(path: Path) -> None:
        meta = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "kind": kind,
            "experiment": experiment,
            "step": int(step),
            "metrics": _plain(metrics or {}),
            "versions": package_versions(),
            "git_commit": git_commit(),
            "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "sha256": {WEIGHTS: sha256_file(path.parent / WEIGHTS), CONFIG: hashlib.sha256(cfg_bytes).hexdigest()},
            **_plain(extra_meta or {}),
        }
        path.write_text(json.dumps(meta, indent=2) + "\n")

    write_dir_atomically(directory, {WEIGHTS: write_weights, CONFIG: cfg_bytes, META: write_meta})
    return directory


REPO_ROOT = Path(__file__).resolve().parents[1]


def repo_path(path: str | Path) -> Path:
    """A repository-relative path (``checkpoints/...``) from any working directory; an absolute path, or one
    that exists from here, is returned unchanged."""
    p = Path(path).expanduser()
    if p.is_absolute() or p.exists():
        return p
    return REPO_ROOT / p


def resolve_checkpoint_dir(path: str | Path) -> Path:
    """Accept a checkpoint folder, a run folder holding ``checkpoint/``, or a file inside a checkpoint."""
    p = Path(path).expanduser()
    if p.is_file() and p.name in (WEIGHTS, CONFIG, META):
        p = p.parent
    if p.is_dir() and not (p / META).exists() and (p / "checkpoint" / META).exists():
        p = p / "checkpoint"
    if not p.exists():
        raise CheckpointError(f"checkpoint not found: {p}")
    if not p.is_dir():
        raise CheckpointError(f"not a checkpoint directory (expected {WEIGHTS}, {CONFIG}, {META}): {p}")
    return p


def _read_meta(path: str | Path) -> tuple[Path, dict[str, Any]]:
    """The checkpoint folder and its parsed, format-checked ``meta.json`` (files present; not hashed)."""
    recover_dir(Path(path).expanduser())
    d = resolve_checkpoint_dir(path)
    for name in (META, WEIGHTS, CONFIG):
        if not (d / name).is_file():
            raise CheckpointError(f"checkpoint {d} is incomplete: {name} is missing")
    try:
        meta = json.loads((d / META).read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CheckpointError(f"{d / META} is not valid JSON (truncated or corrupt): {exc}") from exc
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise CheckpointError(f"{d / META} is not an irobotics checkpoint (format={meta.get('format') if isinstance(meta, dict) else None!r})")
    _check_meta_types(meta, d / META)
    if int(meta.get("format_version", -1)) > FORMAT_VERSION:
        raise CheckpointError(f"{d} has format_version {meta.get('format_version')}, newer than this irobotics ({FORMAT_VERSION})")
    return d, meta


# the type of each field of meta.json that the loaders read (a field may be absent unless required)
META_TYPES: dict[str, tuple[type, ...]] = {"format_version": (int,), "kind": (str,), "experiment": (str,), "step": (int,),
                                           "metrics": (dict,), "sha256": (dict,)}
META_REQUIRED = ("format_version", "kind", "sha256")


def _check_meta_types(meta: dict[str, Any], where: Path) -> None:
    """A ``CheckpointError`` naming the field when a field of ``meta.json`` has the wrong type (a crafted or
    hand-edited file), instead of a ``KeyError`` / ``AttributeError`` deep in a loader."""
    for key in META_REQUIRED:
        if key not in meta:
            raise CheckpointError(f"{where}: field {key!r} is missing")
    for key, types in META_TYPES.items():
        value = meta.get(key)
        if key in meta and (not isinstance(value, types) or (int in types and isinstance(value, bool))):
            raise CheckpointError(f"{where}: field {key!r} must be {' or '.join(t.__name__ for t in types)}, got {type(value).__name__} {value!r:.60}")
    for name, digest in meta["sha256"].items():
        if not isinstance(digest, str):
            raise CheckpointError(f"{where}: field 'sha256.{name}' must be a hex string, got {type(digest).__name__}")


def read_meta(path: str | Path) -> dict[str, Any]:
    """A checkpoint's ``meta.json`` (kind, experiment, training record...) without reading or hashing the
    weights: for what an evaluation reports about a checkpoint that :func:`read_checkpoint` verifies anyway."""
    return _read_meta(path)[1]


def read_checkpoint(path: str | Path) -> Checkpoint:
    """Read and verify a checkpoint directory without building anything from it."""
    from safetensors.torch import load_file

    d, meta = _read_meta(path)
    for name in (WEIGHTS, CONFIG):
        expected = meta.get("sha256", {}).get(name)
        if expected is None:
            raise CheckpointError(f"{d / META} lacks the SHA-256 of {name}")
        actual = sha256_file(d / name)
        if actual != expected:
            raise CheckpointError(f"{d / name} does not match its SHA-256 in meta.json (truncated or modified): "
                                  f"expected {expected[:12]}..., got {actual[:12]}...")
    try:
        tensors = load_file(str(d / WEIGHTS))
    except Exception as exc:  # safetensors raises its own error types
        raise CheckpointError(f"{d / WEIGHTS} cannot be read as safetensors: {exc}") from exc
    check_finite(tensors, str(d / WEIGHTS))
    try:
        config = yaml.safe_load((d / CONFIG).read_text()) or {}
    except yaml.YAMLError as exc:
        raise CheckpointError(f"{d / CONFIG} is not valid YAML: {' '.join(str(exc).split())}") from exc
    if not isinstance(config, dict):
        raise CheckpointError(f"{d / CONFIG} must hold a mapping (the run's settings), got {type(config).__name__}")
    return Checkpoint(d, tensors, config, meta)


def _plain(obj: Any) -> Any:
    """Convert OmegaConf nodes, dataclasses, numpy and torch scalars into YAML/JSON-safe values."""
    import dataclasses

    import numpy as np
    from omegaconf import DictConfig, ListConfig, OmegaConf

    if isinstance(obj, (DictConfig, ListConfig)):
        return OmegaConf.to_container(obj, resolve=True)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return _plain(dataclasses.asdict(obj))
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (np.generic,)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if type(obj).__module__.startswith("torch") and hasattr(obj, "tolist"):  # a tensor (torch is not imported for this)
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    return obj
