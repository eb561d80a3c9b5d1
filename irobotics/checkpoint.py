"""Checkpoints: ``model.safetensors`` (weights only), ``config.yaml``, ``meta.json``.

* Writes are atomic: everything goes to a sibling temporary folder, which then replaces the target
  with ``os.replace`` (a reader sees the old checkpoint or the new one, never half of one).
* Reading is read-only: a reader never deletes or renames anything, so it cannot break a save in progress. It opens
  the folder once and reads its files relative to that handle (one version, even while a writer swaps in the next);
  in the instant between a writer's two renames it reads the previous version from its ``.NAME.old-*`` copy. Only a
  writer repairs what an interrupted save left (:func:`recover_dir`): the process that holds the run folder's lock
  (``owner``) all of it, any other writer only the leftovers of writers that have ended.
* Files are read within size limits, must be regular files inside the folder (a symbolic link is refused), and
  every failure is one :class:`CheckpointError` line naming the file.
* ``meta.json`` records the format version, the loader ``kind``, experiment, step, metrics, package
  versions, git commit and the SHA-256 of every file; loading verifies them, so a truncated or
  tampered file fails with :class:`CheckpointError` naming the file.
* Loading never unpickles: safetensors for tensors, ``yaml.safe_load`` and ``json`` for the rest.

``irobotics.load_checkpoint(path)`` (:mod:`irobotics.agents.loading`) looks up ``meta["kind"]`` and
returns the ready object (a policy, a classifier, a translator...).
"""

from __future__ import annotations

import datetime as _dt
import errno
import hashlib
import json
import os
import shutil
import socket
import stat
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import yaml

from irobotics.errors import CheckpointError, machine_memory, one_line

if TYPE_CHECKING:  # torch is imported where tensors are handled, so that hashing a data file does not load it
    import torch

FORMAT = "irobotics-checkpoint"
FORMAT_VERSION = 1
WEIGHTS, CONFIG, META = "model.safetensors", "config.yaml", "meta.json"
TEXT_LIMIT = 64 * 2**20  # bytes of a meta.json / config.yaml that are read at most (the published ones: < 3 MiB)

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


def _host() -> str:
    return socket.gethostname().replace("/", "_") or "localhost"


def _atomic_replace_dir(tmp: Path, target: Path) -> None:
    """Swap ``tmp`` into ``target``; an existing ``target`` is moved aside first (``.NAME.old-PID@HOST``), then deleted.
    A kill between the two renames leaves that copy and no ``target``: :func:`recover_dir` puts it back, and readers
    read it meanwhile."""
    old = None
    if target.exists():
        old = target.with_name(f".{target.name}.old-{os.getpid()}@{_host()}")
        if old.exists():
            shutil.rmtree(old)
        os.replace(target, old)
    os.replace(tmp, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _siblings(target: Path, kind: str) -> list[Path]:
    """``target``'s leftovers of ``kind`` (``old``: complete previous versions, newest first; ``tmp``: unfinished)."""
    prefix = f".{target.name}.{kind}-"
    try:
        names = [n for n in os.listdir(target.parent) if n.startswith(prefix)]
    except OSError:
        return []
    found = []
    for n in names:
        try:
            found.append((os.stat(target.parent / n).st_mtime, target.parent / n))
        except OSError:  # gone meanwhile (its writer finished)
            pass
    return [p for _, p in sorted(found, key=lambda x: x[0], reverse=True)]


def _writer(left: Path, kind: str) -> tuple[int, str | None] | None:
    """(pid, host) of the writer that left ``left`` (``.NAME.tmp-PID@HOST-XXXX``, ``.NAME.old-PID@HOST``, or the older
    ``.NAME.old-PID``); None when the name does not say."""
    rest = left.name.split(f".{kind}-", 1)[-1]
    if kind == "tmp":
        rest = rest.rsplit("-", 1)[0] if "-" in rest else ""
    pid, _, host = rest.partition("@")
    return (int(pid), host or None) if pid.isdigit() else None


def _ended(writer: tuple[int, str | None] | None) -> bool:
    """Whether the process that wrote a leftover has certainly ended (this host, no such pid)."""
    if writer is None:
        return False
    pid, host = writer
    if (host is not None and host != _host()) or pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:
        return False
    return False


def recover_dir(target: Path, *, owner: bool = False) -> None:
    """Repair what a killed :func:`write_dir_atomically` left next to ``target``: when ``target`` is missing, the
    newest complete ``.NAME.old-*`` copy becomes ``target`` again; then the other ``.old-*`` and every ``.tmp-*`` folder
    of ``target`` is deleted (a ``.tmp-*`` folder is never trusted: it may be half written).

    Only writers call it. ``owner``: this process holds the lock of the run folder (:func:`irobotics.config.claim_run`),
    so no other process writes there and every leftover not of this process goes; otherwise only those whose writer has
    ended (their names carry its pid and host) are touched, so that a save in progress elsewhere is never broken."""
    target = Path(target)
    if not target.parent.is_dir():
        return

    def removable(left: Path, kind: str) -> bool:
        w = _writer(left, kind)
        if owner:
            return w is None or w[0] != os.getpid() or (w[1] is not None and w[1] != _host())
        return _ended(w)

    olds = _siblings(target, "old")
    if not target.exists() and olds and removable(olds[0], "old"):
        os.replace(olds.pop(0), target)
    for left, kind in [*((p, "old") for p in olds), *((p, "tmp") for p in _siblings(target, "tmp"))]:
        if removable(left, kind):
            shutil.rmtree(left, ignore_errors=True)


def write_dir_atomically(target: Path, files: Mapping[str, bytes | Path | callable], *, owner: bool = False) -> None:
    """Write a directory of files all at once. Values: bytes, or a callable ``f(path)`` that writes. The folder
    and its files get the usual permissions of the user's umask (readable by the group), not ``mkdtemp``'s 0700.
    ``owner``: the caller holds the run folder's lock (see :func:`recover_dir`)."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    recover_dir(target, owner=owner)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-{os.getpid()}@{_host()}-", dir=target.parent))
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


# -- reading, read-only ----------------------------------------------------------------------------
class _Replaced(Exception):
    """The folder being read was swapped for a newer version meanwhile: read again."""


READ_TRIES = 40  # versions a reader tries before it gives up on a folder that a writer keeps replacing


def _swapped(folder: Path, dfd: int) -> bool:
    try:
        now = os.stat(folder)
    except FileNotFoundError:
        return True
    mine = os.fstat(dfd)
    return (now.st_ino, now.st_dev) != (mine.st_ino, mine.st_dev)


def _read_version(folder: Path, names: tuple[str, ...], read: Mapping[str, int], missing: str) -> dict[str, bytes]:
    """The files ``names`` of one version of ``folder`` (opened once: a swap meanwhile raises :class:`_Replaced`);
    the contents of those in ``read`` (name -> size limit)."""
    try:
        dfd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    except FileNotFoundError:
        raise _Replaced from None
    except NotADirectoryError:
        raise CheckpointError(f"not a checkpoint directory (expected {WEIGHTS}, {CONFIG}, {META}): {folder}") from None
    out: dict[str, bytes] = {}
    try:
        for name in names:
            try:
                fd = os.open(name, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, dir_fd=dfd)
            except FileNotFoundError:
                if _swapped(folder, dfd):
                    raise _Replaced from None
                raise CheckpointError(missing.format(folder=folder, name=name)) from None
            except OSError as exc:
                if exc.errno == errno.ELOOP:
                    raise CheckpointError(f"{folder / name} is a symbolic link: the files of a checkpoint must be its own "
                                          "regular files, inside its folder") from None
                raise CheckpointError(f"{folder / name} cannot be opened: {exc.strerror}") from None
            try:
                st = os.fstat(fd)
                if not stat.S_ISREG(st.st_mode):
                    raise CheckpointError(f"{folder / name} is not a regular file")
                if name in read:
                    if st.st_size > read[name]:
                        raise CheckpointError(f"{folder / name} holds {st.st_size} bytes, more than the {read[name]} a "
                                              "checkpoint's file may hold here (a crafted or wrong file?)")
                    with os.fdopen(os.dup(fd), "rb") as f:
                        out[name] = f.read(read[name] + 1)
                    if len(out[name]) > read[name]:
                        raise CheckpointError(f"{folder / name} grew past {read[name]} bytes while it was read")
            finally:
                os.close(fd)
    finally:
        os.close(dfd)
    return out


def readable_version(folder: str | Path) -> Path | None:
    """``folder``, or while it is missing (a writer between its two renames, or killed there) its newest complete
    ``.NAME.old-*`` copy; None when neither exists. Read-only."""
    folder = Path(folder)
    if folder.exists():
        return folder
    old = next(iter(_siblings(folder, "old")), None)
    # (checked again: a writer puts the new version in place before it deletes the old copy)
    return old if old is not None else (folder if folder.exists() else None)


def read_files(folder: str | Path, names: tuple[str, ...], read: Mapping[str, int],
               missing: str = "checkpoint {folder} is incomplete: {name} is missing") -> tuple[Path, dict[str, bytes]] | None:
    """One consistent version of a folder that :func:`write_dir_atomically` replaces as a whole, read without
    changing anything: (the folder read, name -> bytes of ``read``'s files), the files of ``names`` checked to be
    there (``missing`` names the absent one). While a writer is between its two renames the previous version is read
    from its ``.NAME.old-*`` copy. None when there is no version at all."""
    folder = Path(folder)
    for attempt in range(READ_TRIES):
        source = readable_version(folder)
        if source is None:
            return None
        try:
            return source, _read_version(source, names, read, missing)
        except _Replaced:
            time.sleep(min(0.0005 * 2 ** attempt, 0.05))
    raise CheckpointError(f"{folder} was replaced {READ_TRIES} times while it was read: is something rewriting it without pause?")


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
    """Accept a checkpoint folder, a run folder holding ``checkpoint/``, or a file inside a checkpoint (read-only; a
    folder that a writer is replacing right now, or that a kill left as its ``.NAME.old-*`` copy, counts)."""
    p = Path(path).expanduser()
    if p.name in (WEIGHTS, CONFIG, META) and (p.is_file() or p.is_symlink()):
        p = p.parent
    sub = p / "checkpoint"
    if p.is_dir() and not os.path.lexists(p / META) and readable_version(sub) is not None:
        p = sub
    if readable_version(p) is None:
        raise CheckpointError(f"checkpoint not found: {p}")
    if p.is_file():
        raise CheckpointError(f"not a checkpoint directory (expected {WEIGHTS}, {CONFIG}, {META}): {p}")
    return p


def _parse_meta(data: bytes, where: Path) -> dict[str, Any]:
    try:
        meta = json.loads(data)
    except (ValueError, UnicodeDecodeError, RecursionError) as exc:  # (RecursionError: nested deeper than Python recurses)
        raise CheckpointError(f"{where} is not valid JSON (truncated or corrupt): {type(exc).__name__} {one_line(exc, 160)}") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise CheckpointError(f"{where} is not an irobotics checkpoint (format={meta.get('format') if isinstance(meta, dict) else None!r:.60})")
    _check_meta_types(meta, where)
    if meta["format_version"] > FORMAT_VERSION:
        raise CheckpointError(f"{where.parent} has format_version {meta['format_version']}, newer than this irobotics ({FORMAT_VERSION})")
    return meta


def _read_meta(path: str | Path) -> tuple[Path, dict[str, Any]]:
    """The checkpoint folder and its parsed, format-checked ``meta.json`` (files present; not hashed). Read-only."""
    got = read_files(resolve_checkpoint_dir(path), (META, WEIGHTS, CONFIG), {META: TEXT_LIMIT})
    if got is None:
        raise CheckpointError(f"checkpoint not found: {Path(path).expanduser()}")
    d, data = got
    return d, _parse_meta(data[META], d / META)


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
            raise CheckpointError(f"{where}: field 'sha256.{one_line(name, 60)}' must be a hex string, got {type(digest).__name__}")


def read_meta(path: str | Path) -> dict[str, Any]:
    """A checkpoint's ``meta.json`` (kind, experiment, training record...) without reading or hashing the
    weights: for what an evaluation reports about a checkpoint that :func:`read_checkpoint` verifies anyway."""
    return _read_meta(path)[1]


def read_checkpoint(path: str | Path) -> Checkpoint:
    """Read and verify a checkpoint directory without building anything from it; read-only (see the module
    docstring): what is hashed is what is loaded, from one version of the folder."""
    from safetensors.torch import load

    got = read_files(resolve_checkpoint_dir(path), (META, WEIGHTS, CONFIG),
                     {META: TEXT_LIMIT, CONFIG: TEXT_LIMIT, WEIGHTS: max(machine_memory() // 2, 1 << 20)})
    if got is None:
        raise CheckpointError(f"checkpoint not found: {Path(path).expanduser()}")
    d, data = got
    meta = _parse_meta(data[META], d / META)
    for name in (WEIGHTS, CONFIG):
        expected = meta["sha256"].get(name)
        if expected is None:
            raise CheckpointError(f"{d / META} lacks the SHA-256 of {name}")
        actual = hashlib.sha256(data[name]).hexdigest()
        if actual != expected:
            raise CheckpointError(f"{d / name} does not match its SHA-256 in meta.json (truncated or modified): "
                                  f"expected {expected[:12]}..., got {actual[:12]}...")
    try:
        tensors = load(data[WEIGHTS])
    except Exception as exc:  # safetensors raises its own error types
        raise CheckpointError(f"{d / WEIGHTS} cannot be read as safetensors: {one_line(exc, 200)}") from exc
    check_finite(tensors, str(d / WEIGHTS))
    try:
        config = yaml.safe_load(data[CONFIG].decode()) or {}
    except (yaml.YAMLError, UnicodeDecodeError, RecursionError, ValueError) as exc:
        raise CheckpointError(f"{d / CONFIG} is not valid YAML: {type(exc).__name__} {one_line(exc, 200)}") from exc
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
