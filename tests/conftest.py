import os
import subprocess
from pathlib import Path

import pytest

from .cli_runner import run_cli

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("MUJOCO_GL", "osmesa")

# A training budget that finishes in seconds on 2 cores.
TINY_DDQN = [
    "agent.total_frames=3200", "agent.num_envs=8", "agent.learning_starts=800", "agent.batch_size=64",
    "agent.buffer_size=5000", "agent.dev_every=1600", "agent.checkpoint_every=800", "agent.dev_episodes=4",
    "env.episode_steps=100", "eval.episodes=4", "progress=false", "num_threads=1",
]


@pytest.fixture
def cli():
    return run_cli


def run_dir_of(proc: subprocess.CompletedProcess) -> Path:
    for line in proc.stdout.splitlines():
        if "run directory: " in line:
            return Path(line.split("run directory: ", 1)[1].strip())
    raise AssertionError(f"no run directory printed:\n{proc.stdout[-2000:]}")


@pytest.fixture(scope="module")
def one_torch_thread():
    """One torch thread for a module's tests (the small models run faster so on the shared 2 cores)."""
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)
