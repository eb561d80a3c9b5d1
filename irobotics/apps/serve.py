"""``python -m irobotics.apps.serve [--host 127.0.0.1] [--port 8000]``: the robot's touch-pad web app
(:mod:`irobotics.apps.server`) under uvicorn, on the loopback address unless told otherwise.

``--config robot.yaml`` reads the fields of :class:`irobotics.apps.robot.RobotConfig` (checkpoint paths,
``providers: {weather: package.module:Class}``, ``policy_on``, ``steps_per_turn``, ...);
``--provider FUNCTION=package.module:Class`` replaces a QA function's provider (e.g. a real weather service),
``--policy`` starts with the robot's policy acting between turns, ``--seed`` fixes the robots' seeds,
``--conversation-minutes`` is how long a conversation lives without a request (30), ``--max-conversations`` how many live at once
(5,000). Speech to text (:mod:`irobotics.apps.stt`) is built at start (a few seconds) unless ``--no-stt``;
``--stt-engine`` picks Whisper (the default where installed) or PocketSphinx.

Stalled connections are closed: ``--keep-alive-timeout`` (5 s) is how long an idle kept-alive connection waits for its
next request (uvicorn's ``timeout_keep_alive``); ``--header-timeout`` (10 s) is the time a connection has, from its
opening or its last response, for a whole request line and headers (:func:`timed_h11`: a client that sends part of them
gets 408, one that sends nothing is closed); ``--body-timeout`` (30 s) the time a request has for its whole body once
its headers are in (408; :class:`irobotics.apps.server.BodyLimit`).
"""

from __future__ import annotations

import argparse
import json
import logging

from irobotics.errors import ConfigError

log = logging.getLogger(__name__)


KEEP_ALIVE_TIMEOUT = 5.0  # seconds an idle kept-alive connection stays open (uvicorn's timeout_keep_alive)
HEADER_TIMEOUT = 10.0  # seconds a connection has for a request's line and headers
BODY_TIMEOUT = 30.0  # = irobotics.apps.server.BODY_TIMEOUT (not imported here: --help stays quick)


def timed_h11(header_timeout: float = HEADER_TIMEOUT) -> type:
    """uvicorn's h11 protocol with a deadline for each request's line and headers: ``header_timeout`` seconds from the
    connection's opening, then from each response's end. A connection that has sent part of a request by then gets
    408 ``{"error": "request: ..."}`` and is closed; one that has sent nothing is closed. (uvicorn alone keeps a
    connection that sends nothing, or a byte now and then, open for ever.)"""
    import h11
    from uvicorn.protocols.http.h11_impl import H11Protocol

    seconds = float(header_timeout)
    body = json.dumps({"error": f"request: the request line and headers did not arrive within {seconds:g} s"},
                      separators=(",", ":")).encode()
    late = (b"HTTP/1.1 408 Request Timeout\r\ncontent-type: application/json\r\ncontent-length: %d\r\n"
            b"connection: close\r\n\r\n" % len(body)) + body

    class TimedH11Protocol(H11Protocol):
        _headers_timer = None

        def _arm(self) -> None:
            if self._headers_timer is not None:
                self._headers_timer.cancel()
            self._headers_timer = self.loop.call_later(seconds, self._headers_late)

        def _headers_late(self) -> None:
            self._headers_timer = None
            if self.transport is None or self.transport.is_closing():
                return
            if self.conn.their_state is not h11.IDLE or (self.cycle is not None and not self.cycle.response_complete):
                return  # a request is in (its body has BodyLimit's deadline) or being answered
            if self.conn.trailing_data[0]:
                self.transport.write(late)
            self.transport.close()

        def connection_made(self, transport) -> None:  # type: ignore[override]
            super().connection_made(transport)
            self._arm()

        def on_response_complete(self) -> None:
            self._arm()
            super().on_response_complete()

        def connection_lost(self, exc) -> None:
            if self._headers_timer is not None:
                self._headers_timer.cancel()
                self._headers_timer = None
            super().connection_lost(exc)

    return TimedH11Protocol


def uvicorn_options(host: str = "127.0.0.1", port: int = 8000, keep_alive_timeout: float = KEEP_ALIVE_TIMEOUT,
                    header_timeout: float = HEADER_TIMEOUT, log_level: str = "info") -> dict:
    """The keyword arguments of ``uvicorn.run`` / ``uvicorn.Config`` the server runs under: h11 with :func:`timed_h11`
    and uvicorn's keep-alive timeout; a ``ConfigError`` for a timeout that is not > 0."""
    if not (0 < keep_alive_timeout < float("inf") and 0 < header_timeout < float("inf")):
        raise ConfigError(f"--keep-alive-timeout and --header-timeout must be > 0 seconds, got {keep_alive_timeout:g} "
                          f"and {header_timeout:g}")
    return {"host": host, "port": port, "http": timed_h11(header_timeout), "timeout_keep_alive": keep_alive_timeout,
            "log_level": log_level, "access_log": False}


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
    ap.add_argument("--stt-engine", choices=["whisper", "pocketsphinx"], default=None,
                    help="speech to text: Whisper (default where installed: fewer errors) or PocketSphinx (about 4 times less CPU "
                         "per utterance: more speakers at once)")
    ap.add_argument("--keep-alive-timeout", metavar="SECONDS", type=float, default=KEEP_ALIVE_TIMEOUT,
                    help="an idle kept-alive connection is closed after this long")
    ap.add_argument("--header-timeout", metavar="SECONDS", type=float, default=HEADER_TIMEOUT,
                    help="a request's line and headers must arrive within this long (else 408, closed)")
    ap.add_argument("--body-timeout", metavar="SECONDS", type=float, default=BODY_TIMEOUT,
                    help="a request's body must arrive within this long of its headers (else 408, closed)")
    ap.add_argument("--log-level", default="info")
    a = ap.parse_args(argv)
    for flag, v in (("--keep-alive-timeout", a.keep_alive_timeout), ("--header-timeout", a.header_timeout),
                    ("--body-timeout", a.body_timeout)):
        if not 0 < v < float("inf"):  # NaN too
            ap.error(f"{flag}: must be a number of seconds > 0, got {v:g}")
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

            ok, why = stt_available(a.stt_engine)
            if ok:
                transcriber = shared_transcriber(a.stt_engine)
            elif a.stt_engine is not None:
                raise ConfigError(f"--stt-engine {a.stt_engine}: {why}")
            else:
                log.warning("speech to text is off: %s", why)
        app = create_app(config, seed=a.seed, session_ttl=a.session_minutes * 60, max_sessions=a.max_sessions,
                         transcriber=transcriber, stt=not a.no_stt, body_timeout=a.body_timeout)
        options = uvicorn_options(a.host, a.port, a.keep_alive_timeout, a.header_timeout, a.log_level.lower())
    except ConfigError as exc:
        ap.error(str(exc))
    if a.host not in ("127.0.0.1", "localhost", "::1"):
        log.warning("serving on %s: the robot's page is reachable from other machines", a.host)
    log.info("the robot's page: http://%s:%d/", a.host, a.port)
    uvicorn.run(app, **options)


if __name__ == "__main__":
    main()
