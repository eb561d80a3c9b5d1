"""The ``device`` setting of every trainer: ``cpu``, ``cuda`` / ``cuda:N`` (a clear error when CUDA is absent) or
``auto`` (the first GPU when there is one, else the CPU). Trainers build their models on the CPU (so a seed gives
the same initial weights on every device), move them to the resolved device and move every batch there;
checkpoints and train states are always written from CPU tensors, so what a GPU run saves loads on a CPU-only
machine. The inference objects (chit-chat, style judge / LM / translators, the VQG generator) run where their
weights are (``.to(device)``) and hand back CPU results.

The torch random state of a run is the CPU generator's plus, on a GPU, the CUDA generator's of that device
(:func:`rng_state` / :func:`set_rng_state`): a resumed run draws what an uninterrupted one would.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from irobotics.errors import ConfigError

if TYPE_CHECKING:
    import torch


def resolve_device(name: str = "cpu"):
    """The ``torch.device`` of the ``device`` setting, or :class:`ConfigError` naming it."""
    import torch

    name = str(name)
    if name == "auto":
        return torch.device("cuda", 0) if torch.cuda.is_available() else torch.device("cpu")
    if name == "cpu":
        return torch.device("cpu")
    if name == "cuda" or name.startswith("cuda:"):
        if not torch.cuda.is_available():
            why = "this torch was built without CUDA" if torch.version.cuda is None else "no CUDA device is visible"
            raise ConfigError(f"device: {name} requested but CUDA is not available ({why}); use device=cpu or device=auto")
        index = int(name.split(":", 1)[1]) if ":" in name else 0
        if index >= torch.cuda.device_count():
            raise ConfigError(f"device: {name} requested but only {torch.cuda.device_count()} CUDA device(s) exist")
        return torch.device("cuda", index)
    raise ConfigError(f"device: must be cpu, cuda, cuda:N or auto, got {name!r}")


def module_device(module: "torch.nn.Module") -> "torch.device":
    """The device of a module's first parameter (or buffer); the CPU for a module without any."""
    import torch

    for t in module.parameters():
        return t.device
    for t in module.buffers():
        return t.device
    return torch.device("cpu")


def rng_state(device: "torch.device | str | None" = None) -> dict[str, Any]:
    """The torch random state a train state records: the CPU generator's and, on a CUDA device, that device's."""
    import torch

    out = {"cpu": torch.get_rng_state()}
    device = torch.device(device) if device is not None else None
    if device is not None and device.type == "cuda":
        out["cuda"] = torch.cuda.get_rng_state(device)
    return out


def set_rng_state(state: Any, device: "torch.device | str | None" = None) -> None:
    """Restore :func:`rng_state` (or a bare CPU state of older train states). A CUDA state is restored only on a
    CUDA device (a GPU run resumed on the CPU keeps its CPU stream)."""
    import torch

    if not isinstance(state, dict):
        torch.set_rng_state(state)
        return
    torch.set_rng_state(state["cpu"])
    device = torch.device(device) if device is not None else None
    if "cuda" in state and device is not None and device.type == "cuda":
        torch.cuda.set_rng_state(state["cuda"], device)


def cpu_state(module: "torch.nn.Module") -> dict[str, "torch.Tensor"]:
    """A CPU copy of ``module.state_dict()`` (a "best weights so far" snapshot that holds no GPU memory)."""
    return {k: v.detach().to("cpu", copy=True) for k, v in module.state_dict().items()}
