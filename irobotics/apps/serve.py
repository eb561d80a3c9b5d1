"""``python -m irobotics.apps.serve [--host 127.0.0.1] [--port 8000]``: the robot's touch-pad web app
(:mod:`irobotics.apps.server`) under uvicorn, on the loopback address unless told otherwise.

``--config robot.yaml`` reads the fields of :class:`irobotics.apps.robot.RobotConfig` (checkpoint paths,
``providers: {weather: package.module:Class}``, ``policy_on``, ``steps_per_turn``, ...);
``--provider FUNCTION=package.module:Class`` replaces a QA function's provider (e.g. a real weather service),
``--policy`` starts with the robot's policy acting between turns, ``--seed`` fixes the robots' seeds,
``--conversation-minutes`` is how long a conversation lives without a request (30), ``--max-conversations`` how many live at once
(5,000). Speech to text (:mod:`irobotics.apps.stt`) is built at start (a few seconds) unless ``--no-stt``.
"""

from __future__ import annotations

import argparse
import logging

from irobotics.errors import ConfigError

log = logging.getLogger(__name__)


def parse_providers(items: list[str]) -> dict[str, str]:
    out = {}
    for item in items:
        name, sep, spec = item.partition("=")
        if not sep or not name or not spec:
            raise ConfigError(f"--provider: expected FUNCTION=package.module:Class, got {item!r}")
        out[name.strip()] = spec.strip()
    return out


def read_config(path: str) -> dict:
    """The mapping in a YAML file; a ``ConfigError`` names the file when it cannot be read or is not a mapping."""
    import yaml

    try:
        with open(path, encoding="utf-8") as f:
            values = yaml.safe_load(f) or {}
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise ConfigError(f"--config {path}: cannot read it: {exc}") from exc
    if not isinstance(values, dict) or not isinstance(values.get("providers", {}), dict):
        raise ConfigError(f"--config {path}: expected a mapping of RobotConfig fields (providers: a mapping)")
    return values


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m irobotics.apps.serve", description="Talk to the robot in a browser.")
    ap.add_argument("--host", default="127.0.0.1", help="address to bind (default: loopback only)")
    ap.add_argument("--port", type=int, default=8000)
    ap.add_argument("--config", default=None, metavar="FILE.yaml", help="RobotConfig fields")
    ap.add_argument("--provider", action="append", default=[], metavar="FUNCTION=MODULE:CLASS")
    ap.add_argument("--policy", action="store_true", help="the policy acts between turns from the start")
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--conversation-minutes", dest="session_minutes", metavar="MINUTES", type=float, default=30.0,
                    help="a conversation expires after this long without a request")
    ap.add_argument("--max-conversations", dest="max_sessions", metavar="N", type=int, default=5000)
    ap.add_argument("--no-stt", action="store_true", help="no speech to text (the page's microphone is off)")
    ap.add_argument("--log-level", default="info")
    a = ap.parse_args(argv)
    logging.basicConfig(level=a.log_level.upper(), format="%(asctime)s %(name)s %(levelname)s %(message)s")
    import torch
    import uvicorn

    from irobotics.apps.robot import robot_config
    from irobotics.apps.server import create_app

    torch.set_num_threads(1)
    try:
        values = read_config(a.config) if a.config else {}
        values["providers"] = {**values.get("providers", {}), **parse_providers(a.provider)}
        if a.policy:
            values["policy_on"] = True
        config = robot_config(values)
        if a.session_minutes <= 0 or a.max_sessions < 1:
            raise ConfigError("--conversation-minutes must be > 0 and --max-conversations >= 1")
        transcriber = None
        if not a.no_stt:
            from irobotics.apps.stt import shared_transcriber, stt_available

            ok, why = stt_available()
            if ok:
                transcriber = shared_transcriber()
            else:
                log.warning("speech to text is off: %s", why)
        app = create_app(config, seed=a.seed, session_ttl=a.session_minutes * 60, max_sessions=a.max_sessions,
                         transcriber=transcriber, stt=not a.no_stt)
    except ConfigError as exc:
        ap.error(str(exc))
    if a.host not in ("127.0.0.1", "localhost", "::1"):
        log.warning("serving on %s: the robot's page is reachable from other machines", a.host)
    log.info("the robot's page: http://%s:%d/", a.host, a.port)
    uvicorn.run(app, host=a.host, port=a.port, log_level=a.log_level.lower(), access_log=False)


if __name__ == "__main__":
    main()
