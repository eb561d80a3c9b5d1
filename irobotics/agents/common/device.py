"""The ``device`` setting of every trainer: ``cpu``, ``cuda`` / ``cuda:N`` (a clear error when CUDA is absent) or
``auto`` (the first GPU when there is one, else the CPU). Trainers build their models on the resolved device and
move every batch there; checkpoints are always written from CPU tensors."""

from __future__ import annotations

from irobotics.errors import ConfigError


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


def cpu_only(name: str, trainer: str):
    """For the trainers that run on the CPU only (the FSS-CNN's online learning, the style-transfer and VQG
    stages): ``auto`` is the CPU (logged), ``cuda`` a :class:`ConfigError` rather than a setting silently ignored."""
    import logging

    import torch

    device = resolve_device(name)
    if device.type != "cpu":
        if str(name) == "auto":
            logging.getLogger(__name__).info("device=auto: the %s trainer runs on the CPU", trainer)
            return torch.device("cpu")
        raise ConfigError(f"device: the {trainer} trainer runs on the CPU only, got {name!r}; use device=cpu or device=auto")
    return device
