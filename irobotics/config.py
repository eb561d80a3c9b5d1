"""Structured configs (dataclasses) registered with Hydra's ConfigStore.

Every YAML in ``configs/<group>/`` extends one schema here through its defaults list, so a wrong key
or a wrong type fails while Hydra composes the config; :func:`validate` then builds the dataclasses
(``OmegaConf.to_object``), whose ``__post_init__`` checks values (ranges, signs) and raises
:class:`irobotics.errors.ConfigError` naming the field. Both happen before any work starts.

Systems add their schemas with :func:`register_schema` (in :mod:`irobotics.schemas`); ``train.py`` /
``eval.py`` call :func:`irobotics.schemas.register_all` once before composing.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from omegaconf import MISSING, DictConfig, OmegaConf

from irobotics.errors import CheckpointError, ConfigError, check, check_memory


@dataclass
class PathsConfig:
    run_root: str = "runs"  # runs go to <run_root>/<experiment>/<date_time>/
    checkpoints: str = "checkpoints"  # published checkpoints, <checkpoints>/<experiment>/

    def __post_init__(self) -> None:
        for key in ("run_root", "checkpoints"):
            value = getattr(self, key)
            check(isinstance(value, str) and value.strip() != "", f"paths.{key}",
                  f"must name a folder, got {value!r} (an empty one would put the runs at the file system's root)")


@dataclass
class LoggerConfig:
    name: str = "tensorboard"
    enabled: bool = True
    log_every: int = 1000  # environment steps (or optimisation steps) between scalar writes

    def __post_init__(self) -> None:
        check(self.name in ("tensorboard", "none"), "logger.name", f"must be 'tensorboard' or 'none', got {self.name!r}")
        check(self.log_every >= 1, "logger.log_every", f"must be >= 1, got {self.log_every}")


TARGET_OPS = (">=", ">", "<=", "<")
EPISODE_BYTES = 1024  # what an evaluation keeps per episode at the least (its seed, its results): eval.episodes' bound
SEED_LIMIT = 2**63  # every seed, of a run, an evaluation or an env: 0 <= seed < 2**63


def check_seed(value: int, field: str, note: str = "") -> None:
    check(0 <= int(value) < SEED_LIMIT, field, f"seeds must be in [0, 2**63), got {value}{note}")


@dataclass
class TargetConfig:
    """One target of an experiment (``eval.targets``): ``metric OP value`` or ``metric OP ref``.

    ``metric`` and ``ref`` are paths into ``metrics.json`` (``rsr.ddqn``, ``ise.tracking.smc``: keys may
    themselves contain dots; the longest key that exists is taken at each level). A target whose metric
    is absent is logged as an error and not met, unless ``required`` is false (targets on optional
    baselines), in which case it is left out.
    """

    name: str = MISSING
    metric: str = MISSING
    op: str = ">="
    value: Optional[float] = None
    ref: Optional[str] = None
    required: bool = True

    def __post_init__(self) -> None:
        check(self.op in TARGET_OPS, f"eval.targets.{self.name}.op", f"must be one of {TARGET_OPS}, got {self.op!r}")
        check((self.value is None) != (self.ref is None), f"eval.targets.{self.name}",
              "give exactly one of value (a threshold) and ref (another metric)")


@dataclass
class EvalConfig:
    checkpoint_kind: Optional[str] = None  # the kind of checkpoint this experiment evaluates; null: none (analytic)
    paper: dict[str, Any] = field(default_factory=dict)  # the paper's figures, reported next to the measured ones
    targets: list[TargetConfig] = field(default_factory=list)
    episodes: int = 100
    seeds: list[int] = field(default_factory=list)  # one per episode; empty -> seed_base + range(episodes)
    seed: Optional[int] = None  # the evaluation seed; when set it replaces seed_base
    seed_base: int = 1_000_000  # evaluation seeds never overlap training seeds (< 1e6 by convention)
    baselines: list[str] = field(default_factory=list)
    baseline_checkpoints: dict[str, str] = field(default_factory=dict)  # e.g. {sb3_dqn: checkpoints/...}
    plot_episode: int = 0  # which evaluation episode the time-series figure shows

    def __post_init__(self) -> None:
        check(self.episodes >= 1, "eval.episodes", f"must be >= 1, got {self.episodes}")
        check_memory({"eval.episodes": (self.episodes * EPISODE_BYTES, f"{self.episodes} episodes' seeds and results, "
                                                                          f"about {EPISODE_BYTES} B each")})
        check(not self.seeds or len(self.seeds) == self.episodes, "eval.seeds",
              f"needs one seed per episode ({self.episodes}), got {len(self.seeds)}")
        check(0 <= self.plot_episode < self.episodes, "eval.plot_episode", f"must be in [0, {self.episodes}), got {self.plot_episode}")
        for name, value in (("eval.seed", self.seed), ("eval.seed_base", self.seed_base), *((f"eval.seeds[{i}]", v) for i, v in enumerate(self.seeds))):
            if value is not None:
                check_seed(value, name)
        if not self.seeds:
            check_seed(self.base_seed() + self.episodes - 1, "eval.seed" if self.seed is not None else "eval.seed_base",
                       f" (its {self.episodes} episodes go up to that)")

    def base_seed(self) -> int:
        """``eval.seed`` when given, else ``eval.seed_base``: where held-out episodes / conditions / data start."""
        return int(self.seed) if self.seed is not None else int(self.seed_base)

    def episode_seeds(self) -> list[int]:
        return list(self.seeds) if self.seeds else [self.base_seed() + i for i in range(self.episodes)]


@dataclass
class RunConfig:
    """The root of every train / eval config."""

    experiment: str = MISSING  # names the run folder and the published checkpoint folder
    task: str = MISSING  # key of irobotics.tasks.TASKS: which train / evaluate functions run
    seed: int = 0
    resume: Optional[str] = None  # a run directory (or its checkpoint/) whose training continues
    checkpoint: Optional[str] = None  # eval: the checkpoint to evaluate (published one by default)
    device: str = "cpu"
    num_threads: int = 2  # torch intra-op threads
    progress: bool = True  # progress bars
    paths: PathsConfig = field(default_factory=PathsConfig)
    logger: LoggerConfig = field(default_factory=LoggerConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    env: Any = None
    agent: Any = None
    data: Any = None  # the `dataset` group, placed at `data` (override fields as data.FIELD=...)

    def __post_init__(self) -> None:
        check(self.num_threads >= 1, "num_threads", f"must be >= 1, got {self.num_threads}")
        check_seed(self.seed, "seed")
        check(self.device in ("cpu", "cuda", "auto") or self.device.startswith("cuda:"), "device",
              f"must be cpu, cuda, cuda:N or auto, got {self.device!r}")


# -- the run folder of ``resume=``: read-only checks, and the lock of the process that writes it -------------------
# (here, below irobotics.run, because :func:`validate` checks ``resume`` before anything is written; irobotics.run
# and irobotics.schemas use the same functions)
TRAIN_STATE, STATE_JSON, STATE_TENSORS = "train_state", "state.json", "state.safetensors"
RUN_LOCK = ".lock"  # in the run folder: flock'ed by the one process that writes the run, which records itself in it
STATE_JSON_LIMIT = 256 * 2**20  # bytes of a train state's state.json / a run's config.yaml that are read at most
HEADER_LIMIT = 100 * 2**20  # a safetensors header (the format's own limit)
STATE_COUNTERS = ("frames", "step", "steps", "pre_step", "epoch", "timesteps", "num_timesteps", "next_checkpoint", "next_dev")


def no_resume(resume: Any) -> bool:
    return resume in (None, "", "None", "null")


@dataclass
class _Held:
    fd: int
    count: int  # the claims of this process (Run objects), released one by one
    pending: bool  # claimed while Hydra resolved hydra.run.dir: handed to the first Run of the folder


_HELD: dict[str, _Held] = {}


def _lock_key(run_dir: str | Path) -> str:
    return os.path.realpath(run_dir)


def holds_run(run_dir: str | Path) -> bool:
    """Whether this process holds the lock of ``run_dir`` (it may then repair what an interrupted save left)."""
    return _lock_key(run_dir) in _HELD


def _holder(fd: int) -> str:
    try:
        info = json.loads(os.pread(fd, 4096, 0) or b"{}")
        return f"pid {int(info['pid'])} on host {info['host']} (since {info['since']})"
    except (OSError, ValueError, KeyError, TypeError):
        return "another process (which has not recorded itself yet)"


def run_lock_holder(run_dir: str | Path) -> str | None:
    """``"pid N on host H (since T)"`` when another process holds the lock of ``run_dir``, else None. Read-only: a
    folder without a lock file, or one whose holder ended, is free."""
    import fcntl

    if holds_run(run_dir):
        return None
    try:
        fd = os.open(Path(run_dir) / RUN_LOCK, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except FileNotFoundError:
        return None
    except OSError as exc:
        return f"an unreadable lock file ({Path(run_dir) / RUN_LOCK}: {exc.strerror})"
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return _holder(fd)
    finally:
        os.close(fd)  # (closing drops the shared lock taken to test it)
    return None


def claim_run(run_dir: str | Path, *, pending: bool = False) -> None:
    """Take the lock of ``run_dir`` for this process (``fcntl.flock`` on ``RUN_LOCK``, which records pid, host and
    start time), or raise a one-line :class:`CheckpointError` naming the process that holds it. Claims of one process
    are counted (:func:`release_run`); ``pending``: a claim made while the run folder is resolved, which the first
    claim of a :class:`irobotics.run.Run` takes over."""
    import datetime as dt
    import errno
    import fcntl
    import socket
    import time

    key = _lock_key(run_dir)
    held = _HELD.get(key)
    if held is not None:
        if held.pending and not pending:
            held.pending = False
        elif not pending:
            held.count += 1
        return
    path = Path(run_dir) / RUN_LOCK
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise CheckpointError(f"{path} is a symbolic link: a run folder's lock must be its own file") from exc
        raise
    for attempt in range(5):  # another process testing the lock (run_lock_holder) holds it for microseconds
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            break
        except BlockingIOError:
            if attempt == 4:
                holder = _holder(fd)
                os.close(fd)
                raise CheckpointError(f"{Path(run_dir)} is in use by {holder}: a run folder has one writer at a time; "
                                      "wait for it to finish (or stop it), then resume") from None
            time.sleep(0.02)
    info = {"pid": os.getpid(), "host": socket.gethostname(), "since": dt.datetime.now().isoformat(timespec="seconds")}
    os.ftruncate(fd, 0)
    os.pwrite(fd, json.dumps(info).encode(), 0)
    _HELD[key] = _Held(fd, 1, pending)


def release_run(run_dir: str | Path) -> None:
    """Give back one claim of ``run_dir``; the last one unlocks it (the lock file stays: deleting it would race)."""
    key = _lock_key(run_dir)
    held = _HELD.get(key)
    if held is None:
        return
    held.count -= 1
    if held.count <= 0:
        del _HELD[key]
        os.close(held.fd)


def _state_copies(state: Path) -> list[Path]:
    """``train_state/`` and, newest first, the complete copies an interrupted save left next to it."""
    def mtime(p: Path) -> float:
        try:
            return p.stat().st_mtime
        except OSError:  # gone meanwhile (its writer finished)
            return 0.0

    return [state, *sorted(state.parent.glob(f".{state.name}.old-*"), key=mtime, reverse=True)]


def find_run_dir(path: str | Path) -> Path:
    """A run folder from itself or from its ``checkpoint/`` / ``train_state/`` subfolder, checked to hold a train
    state to resume from; read-only (what an interrupted save left is repaired by the process that then holds the
    run, :class:`irobotics.run.Run`)."""
    p = Path(path).expanduser()
    if p.name in ("checkpoint", TRAIN_STATE):
        p = p.parent
    if not p.is_dir():
        raise CheckpointError(f"resume: run directory not found: {p}")
    for state in _state_copies(p / TRAIN_STATE):
        # the run's own state (state.json), or SB3 snapshots of its parts (train_state/PART/progress.json)
        if (state / STATE_JSON).exists() or any(state.glob("*/progress.json")) or any(state.glob(".*.old-*/progress.json")):
            return p
    raise CheckpointError(f"resume: {p} has no train_state/ to resume from (was it started with this version?)")


def _read_limited(path: Path, limit: int) -> bytes:
    with open(path, "rb") as f:
        data = f.read(limit + 1)
    if len(data) > limit:
        raise CheckpointError(f"{path} is larger than {limit >> 20} MiB, more than such a file ever holds")
    return data


def safetensors_names(path: Path) -> set[str]:
    """The tensor names of a safetensors file, from its header alone (nothing is loaded)."""
    try:
        with open(path, "rb") as f:
            size = os.fstat(f.fileno()).st_size
            n = int.from_bytes(f.read(8), "little")
            if size < 8 or n > min(size - 8, HEADER_LIMIT):
                raise ValueError(f"its header length {n} does not fit a file of {size} bytes")
            header = json.loads(f.read(n))
        if not isinstance(header, dict):
            raise ValueError("its header is not a mapping")
    except (OSError, ValueError, RecursionError, UnicodeDecodeError) as exc:
        raise CheckpointError(f"{path} cannot be read as safetensors: {' '.join(str(exc).split())}") from None
    return {k for k in header if k != "__metadata__"}


def check_train_state(state: Path) -> None:
    """Check a train state folder as :meth:`irobotics.run.Run.save_train_state` writes it, without loading any tensor:
    ``state.json`` a mapping within the size and depth limits, each tensor it refers to in ``state.safetensors``, the
    counters (``frames``, ``step``...) non-negative integers. A one-line :class:`CheckpointError` naming the file."""
    where = state / STATE_JSON
    try:
        skeleton = json.loads(_read_limited(where, STATE_JSON_LIMIT))
    except (ValueError, UnicodeDecodeError, RecursionError) as exc:
        raise CheckpointError(f"resume: {where} is not valid JSON (truncated, corrupt or nested too deep): "
                              f"{type(exc).__name__} {' '.join(str(exc).split())[:120]}") from None
    if not (isinstance(skeleton, dict) and isinstance(skeleton.get("__dict__"), list)):
        raise CheckpointError(f"resume: {where} must hold a saved mapping (as Run.save_train_state writes it), "
                              f"got {type(skeleton).__name__} {json.dumps(skeleton)[:60]}")
    refs, stack = [], [skeleton]
    while stack:  # (iterative: a crafted file may nest deeper than Python recurses)
        node = stack.pop()
        if isinstance(node, dict):
            if "__tensor__" in node:
                refs.append(node["__tensor__"])
            stack.extend(node.values())
        elif isinstance(node, list):
            stack.extend(node)
    names = safetensors_names(state / STATE_TENSORS) if refs or (state / STATE_TENSORS).exists() else set()
    for ref in refs:
        if not isinstance(ref, str) or ref not in names:
            raise CheckpointError(f"resume: {where} refers to tensor {ref!r:.60}, which {state / STATE_TENSORS} does not hold")
    for item in skeleton["__dict__"]:
        if not (isinstance(item, list) and len(item) == 2):
            raise CheckpointError(f"resume: {where}: an entry of the saved mapping must be a [key, value] pair, got {json.dumps(item)[:60]}")
        key, value = item
        if key in STATE_COUNTERS and not (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
            raise CheckpointError(f"resume: {where}: {key} must be a non-negative integer, got {json.dumps(value)[:60]}")


def check_resume(resume: str | Path) -> Path:
    """What ``resume=PATH`` needs, checked before anything is written (read-only): the run folder, its train state
    (:func:`check_train_state`), a readable ``config.yaml`` and no other process writing the run. The run folder;
    a one-line :class:`ConfigError` otherwise."""
    import yaml

    try:
        d = find_run_dir(resume)
        holder = run_lock_holder(d)
        if holder is not None:
            raise CheckpointError(f"resume: {d} is in use by {holder}: a run folder has one writer at a time; "
                                  "wait for it to finish (or stop it), then resume")
        if (d / "config.yaml").exists():
            try:
                saved = yaml.safe_load(_read_limited(d / "config.yaml", STATE_JSON_LIMIT))
            except (yaml.YAMLError, RecursionError, UnicodeDecodeError, ValueError) as exc:
                raise CheckpointError(f"resume={resume}: {d / 'config.yaml'} is malformed: {type(exc).__name__} "
                                      f"{' '.join(str(exc).split())[:160]}") from None
            if not isinstance(saved, dict):
                raise CheckpointError(f"resume={resume}: {d / 'config.yaml'} is malformed: a mapping expected, got {type(saved).__name__}")
        state = next((s for s in _state_copies(d / TRAIN_STATE) if (s / STATE_JSON).exists()), None)
        if state is not None:
            check_train_state(state)
    except CheckpointError as exc:
        raise ConfigError(str(exc)) from None
    except OSError as exc:
        raise ConfigError(f"resume: cannot read {exc.filename or resume}: {exc.strerror}") from None
    return d


def _swept_keys(sweep_dir: str) -> set[str] | None:
    """The keys a sweep varies (``seed=0,1,2``, ``agent.lr=range(...)``), read from the sweep's ``multirun.yaml``
    (written before any point starts, on every launcher); None when it cannot be read."""
    from pathlib import Path

    try:
        from hydra.core.override_parser.overrides_parser import OverridesParser

        saved = OmegaConf.load(Path(sweep_dir) / "multirun.yaml")
        overrides = OverridesParser.create().parse_overrides(list(saved.hydra.overrides.task))
        return {o.key_or_group for o in overrides if o.is_sweep_override()}
    except Exception:
        return None


def sweep_subdir(num: Any, overrides: Any, sweep_dir: str, override_dirname: str, limit: int = 120) -> str:
    """The folder of one sweep point: ``NUM_KEY=VALUE,...`` of the overrides the sweep varies (``seed=0,1,2`` gives
    ``0_seed=0``, ``1_seed=1``, ...), else Hydra's ``hydra.job.override_dirname`` (the run plumbing excluded by
    ``hydra.job.config.override_dirname.exclude_keys``); ``/`` made ``_``; names longer than ``limit`` keep their
    start and a short hash of the whole."""
    import hashlib

    swept = _swept_keys(sweep_dir)
    if swept:
        items = sorted(str(o) for o in overrides if str(o).split("=", 1)[0].lstrip("+~") in swept)
        name = ",".join(items)
    else:
        name = str(override_dirname)
    name = name.replace("/", "_") or "default"
    if len(name) > limit:
        name = name[:limit] + "-" + hashlib.sha256(name.encode()).hexdigest()[:8]
    return f"{num}_{name}"


def register_resolvers() -> None:
    """The resolvers of ``configs/train.yaml`` / ``eval.yaml`` defined here (``sweep_subdir``); idempotent."""
    if not OmegaConf.has_resolver("sweep_subdir"):
        OmegaConf.register_new_resolver("sweep_subdir", sweep_subdir)


SCHEMAS: dict[tuple[str, str], type] = {}


def register_schema(group: str, name: str, node: type) -> None:
    """Declare ``node`` as the schema ``<name>_schema`` of config group ``group`` (env, agent, dataset)."""
    SCHEMAS[(group, name)] = node


def _unknown_keys(node: Any, prefix: str = "") -> list[str]:
    """Keys of a structured node that its dataclass does not have (``+agent.x=1`` adds them past the schema)."""
    import dataclasses

    if not isinstance(node, DictConfig):
        return []
    out = []
    kind = OmegaConf.get_type(node)
    fields = {f.name for f in dataclasses.fields(kind)} if dataclasses.is_dataclass(kind) else None
    for key in node.keys():
        if fields is not None and key not in fields:
            out.append(f"{prefix}{key}")
        elif not OmegaConf.is_missing(node, key) and not OmegaConf.is_interpolation(node, key):
            out += _unknown_keys(node._get_node(key), f"{prefix}{key}.")
    return out


def _non_finite(obj: Any, prefix: str = "") -> list[tuple[str, float]]:
    """(path, value) of every float in a config tree that is NaN or infinite (no setting takes one)."""
    import dataclasses
    import math

    if isinstance(obj, float):
        return [] if math.isfinite(obj) else [(prefix.rstrip("."), obj)]
    if dataclasses.is_dataclass(obj):
        items = ((f.name, getattr(obj, f.name)) for f in dataclasses.fields(obj))
    elif isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, (list, tuple)):
        items = ((str(i), v) for i, v in enumerate(obj))
    else:
        return []
    return [bad for key, value in items for bad in _non_finite(value, f"{prefix}{key}.")]


def validate(cfg: DictConfig) -> RunConfig:
    """Build the dataclasses (running every ``__post_init__`` check); return the typed config. A key that
    no schema has (``+agent.learning_rate=...``) is refused like a misspelt one."""
    unknown = [k for k in _unknown_keys(cfg) if k != "hydra"]
    if unknown:
        raise ConfigError(f"{unknown[0]}: not a field of its schema" + (f" (also: {', '.join(unknown[1:])})" if unknown[1:] else "")
                          + "; python train.py --cfg job shows the fields")
    try:
        obj = OmegaConf.to_object(cfg)
    except ConfigError:
        raise
    except Exception as exc:  # omegaconf's ValidationError and friends name the key already
        raise ConfigError(str(exc)) from exc
    if not isinstance(obj, RunConfig):
        raise ConfigError("the root config must extend run_schema")
    bad = _non_finite(obj)
    if bad:
        raise ConfigError(f"{bad[0][0]}: must be a finite number, got {bad[0][1]}")
    for group in ("env", "agent"):
        node = getattr(obj, group)
        if isinstance(node, dict):
            raise ConfigError(f"{group}: the YAML for this group must extend a schema (defaults: [<name>_schema])")
    if not no_resume(obj.resume):
        check_resume(obj.resume)
    return obj
