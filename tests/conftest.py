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


# -- the fast set's time budget ---------------------------------------------------------------------
FAST_TEST_BUDGET_S = float(os.environ.get("IROBOTICS_FAST_TEST_BUDGET", "20"))


def _over_budget(session) -> list[tuple[str, float]]:
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if reporter is None:
        return []
    out = []
    for reports in reporter.stats.values():
        for rep in reports:
            if getattr(rep, "when", None) == "call" and "slow" not in getattr(rep, "keywords", {}) and rep.duration > FAST_TEST_BUDGET_S:
                out.append((rep.nodeid, rep.duration))
    return sorted(out, key=lambda x: -x[1])


def pytest_sessionfinish(session, exitstatus):
    """A test not marked ``slow`` whose call takes over the budget (20 s, ``IROBOTICS_FAST_TEST_BUDGET``) fails the
    fast run (``-m "not slow"``, ``make test-fast``) and is named in every run: mark it slow or make it faster. (A
    cold numba cache, in a fresh clone, adds its compile time once to the first test that runs a kernel.)"""
    over = _over_budget(session)
    if not over:
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    lines = [f"{nodeid}: {d:.1f} s" for nodeid, d in over]
    reporter.write_line(f"tests not marked slow over the {FAST_TEST_BUDGET_S:g} s budget: " + "; ".join(lines), red=True)
    if "not slow" in (session.config.getoption("markexpr") or "") and session.exitstatus == 0:
        session.exitstatus = 1
