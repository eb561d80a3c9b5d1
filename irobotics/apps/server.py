"""The robot's touch-pad web app (Wu et al. 2019, Section III-C: "a webpage is made for human to choose different kinds
of chatting, and it is shown on the touch pad mounted on the robot"): a FastAPI application over
:class:`irobotics.apps.robot.Robot`, one robot conversation per browser session.

HTTP API (JSON; the page itself uses it):

| route | does |
|---|---|
| ``GET /`` | the page (``static/index.html``; its CSS and JS under ``/static``, nothing from the network) |
| ``GET /api/info`` | modes, QA functions and their providers, the chit-chat model, speech in and out |
| ``GET /api/state`` | drives, mood, policy toggle, the camera frame (PNG data URL), the robot's question |
| ``POST /api/say`` | ``{"text": str, "mode": "chitchat" or "qa"}`` -> the turn (:class:`~irobotics.apps.robot.Turn`): ``reply``, |
| | ``mode``, ``style``, ``mood``, ``mood_value``, ``drives``, the QA fields, ``audio`` / ``speech`` URLs |
| ``POST /api/policy`` | ``{"on": bool}``: the published DDQN acts between turns, or the robot keeps still |
| ``POST /api/scene`` | the robot looks elsewhere (a new camera frame) |
| ``GET /api/audio/{id}.wav`` | a tune or the spoken reply (eSpeak NG, synthesized on first request) |

Sessions: a random ``irobotics_session`` cookie (HttpOnly, SameSite=Strict), or an ``X-Session-Id`` header for
API clients; at most ``max_sessions`` are kept (the least recently used is dropped). Bad input gets HTTP 400 /
413 / 415 with ``{"error": "<field>: <what is wrong>"}`` and never touches the session: a body that is not UTF-8
JSON, a missing or empty ``text``, more than :data:`~irobotics.apps.robot.MAX_TEXT_CHARS` characters, an unknown
``mode``. The page shows every text with ``textContent`` (never as HTML) under a Content-Security-Policy of
``default-src 'self'``, so HTML or script in what a person types is shown as typed.
"""

from __future__ import annotations

import json
import logging
import secrets
import threading
import time
from collections import OrderedDict
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from irobotics.apps.qa import FUNCTIONS, LABELS, QABot
from irobotics.apps.robot import MAX_TEXT_CHARS, MODES, Models, Robot, RobotConfig
from irobotics.apps.speech import STT_REASON, synthesize, tts_available
from irobotics.errors import ConfigError

log = logging.getLogger(__name__)
STATIC = Path(__file__).parent / "static"
COOKIE = "irobotics_session"
MAX_BODY_BYTES = 64 * 1024
SECURITY_HEADERS = {
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:; media-src 'self' data: blob:; "
                               "object-src 'none'; base-uri 'none'; frame-ancestors 'none'",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
    "Cache-Control": "no-store",
}


class Session:
    def __init__(self, robot: Robot):
        self.robot = robot
        self.last_tick = time.monotonic()
        self.audio: OrderedDict[str, tuple[bytes | None, str | None]] = OrderedDict()  # id -> (wav, or text to speak)

    def add_audio(self, wav: bytes | None = None, text: str | None = None) -> str:
        key = secrets.token_urlsafe(9)
        self.audio[key] = (wav, text)
        while len(self.audio) > 8:
            self.audio.popitem(last=False)
        return key

    def tick(self, seconds: float) -> list[str]:
        """Let the policy act once per ``seconds`` of wall time since the last request (at most 30 steps)."""
        now = time.monotonic()
        n = int((now - self.last_tick) / seconds)
        if n <= 0:
            return []
        self.last_tick += n * seconds
        return self.robot.act(min(n, 30)) if self.robot.policy_on else []


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status)


async def _json_body(request: Request) -> dict:
    """The request's JSON object; a ``ConfigError`` naming the body's problem."""
    raw = await request.body()
    if len(raw) > MAX_BODY_BYTES:
        raise ConfigError(f"body: {len(raw)} bytes is over the limit of {MAX_BODY_BYTES}")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"body: not UTF-8 (byte {exc.start}); send UTF-8 JSON") from exc
    try:
        data = json.loads(text) if text.strip() else {}
    except json.JSONDecodeError as exc:
        raise ConfigError(f"body: not valid JSON ({exc.msg} at character {exc.pos})") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"body: expected a JSON object, got {type(data).__name__}")
    return data


def create_app(config: RobotConfig | None = None, models: Models | None = None, max_sessions: int = 100,
               seed: int | None = None) -> FastAPI:
    """The web app; ``models`` (else loaded from ``config``) are shared by every session. ``seed`` fixes the
    robots' seeds (session k gets ``seed + k``); by default each session draws its own."""
    config = config or RobotConfig()
    models = models or Models.load(config)
    app = FastAPI(title="irobotics: talk to the robot", docs_url=None, redoc_url=None, openapi_url=None)
    sessions: OrderedDict[str, Session] = OrderedDict()
    lock = threading.Lock()
    counter = [0]
    providers = {f: type(p).__name__ for f, p in QABot(models.kb, models.classifier, config.providers).providers.items()}

    def session_of(request: Request) -> tuple[str, Session, bool]:
        sid = request.headers.get("x-session-id") or request.cookies.get(COOKIE)
        with lock:
            if sid and sid in sessions:
                sessions.move_to_end(sid)
                return sid, sessions[sid], False
            sid = secrets.token_urlsafe(18)
            s = seed + counter[0] if seed is not None else secrets.randbelow(2**31)
            counter[0] += 1
            sessions[sid] = Session(Robot(models, config, seed=s))
            while len(sessions) > max_sessions:
                sessions.popitem(last=False)
            return sid, sessions[sid], True

    def respond(payload: Any, sid: str, new: bool, status: int = 200) -> JSONResponse:
        resp = JSONResponse(payload, status_code=status)
        if new:
            resp.set_cookie(COOKIE, sid, httponly=True, samesite="strict", max_age=12 * 3600)
        resp.headers["X-Session-Id"] = sid
        return resp

    @app.middleware("http")
    async def headers(request: Request, call_next):
        response = await call_next(request)
        for k, v in SECURITY_HEADERS.items():
            response.headers.setdefault(k, v)
        return response

    @app.get("/", include_in_schema=False)
    def index() -> FileResponse:
        return FileResponse(STATIC / "index.html", media_type="text/html; charset=utf-8")

    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.get("/api/info")
    def info() -> dict:
        return {"modes": list(MODES), "functions": {f: LABELS[f] for f in FUNCTIONS},
                "providers": providers,
                "chitchat_model": models.chitchat_name, "style_transfer": models.styler is not None,
                "policy_available": models.policy is not None, "tts": tts_available(), "stt": False,
                "stt_reason": STT_REASON, "max_text_chars": MAX_TEXT_CHARS}

    @app.get("/api/state")
    def state(request: Request) -> JSONResponse:
        sid, sess, new = session_of(request)
        acted = sess.tick(config.tick_seconds)
        return respond({**sess.robot.state(), "acted": acted}, sid, new)

    @app.post("/api/say")
    async def say(request: Request) -> JSONResponse:
        try:
            data = await _json_body(request)
            if "text" not in data:
                raise ConfigError("text: missing; send {\"text\": ..., \"mode\": \"chitchat\" | \"qa\"}")
            text, mode = data["text"], data.get("mode", "chitchat")
        except ConfigError as exc:
            return _error(413 if "over the limit" in str(exc) else 400, str(exc))
        sid, sess, new = session_of(request)
        try:
            turn = await _run(sess.robot.say, text, mode)
        except ConfigError as exc:
            return respond({"error": str(exc)}, sid, new, 413 if "over the limit" in str(exc) else 400)
        except Exception as exc:  # noqa: BLE001 - a model failing must not take the page down
            log.exception("turn failed: %r (%s)", text[:80] if isinstance(text, str) else text, mode)
            return respond({"error": f"internal: the robot could not answer ({type(exc).__name__}); see the server log"},
                           sid, new, 500)
        sess.last_tick = time.monotonic()
        out = turn.to_dict()
        if turn.wav is not None:
            out["audio"] = f"/api/audio/{sess.add_audio(wav=turn.wav)}.wav"
        out["speech"] = f"/api/audio/{sess.add_audio(text=turn.reply)}.wav" if tts_available() else None
        return respond(out, sid, new)

    @app.post("/api/policy")
    async def policy(request: Request) -> JSONResponse:
        try:
            data = await _json_body(request)
            on = data.get("on")
            if not isinstance(on, bool):
                raise ConfigError(f"on: expected true or false, got {on!r}")
        except ConfigError as exc:
            return _error(400, str(exc))
        sid, sess, new = session_of(request)
        try:
            sess.robot.set_policy(on)
        except ConfigError as exc:
            return respond({"error": str(exc)}, sid, new, 400)
        sess.last_tick = time.monotonic()
        return respond({"policy_on": sess.robot.policy_on}, sid, new)

    @app.post("/api/scene")
    def scene(request: Request) -> JSONResponse:
        sid, sess, new = session_of(request)
        sess.robot.look_elsewhere()
        return respond(sess.robot.state(), sid, new)

    @app.get("/api/audio/{key}.wav")
    def audio(key: str, request: Request) -> Response:
        sid, sess, new = session_of(request)
        if key not in sess.audio:
            return _error(404, f"audio: no sound {key!r} in this session")
        wav, text = sess.audio[key]
        if wav is None and text is not None:
            wav = synthesize(text)
            if wav is None:
                return _error(503, "audio: text to speech is not available (install espeak-ng)")
            sess.audio[key] = (wav, None)
        return Response(wav, media_type="audio/wav")

    app.state.sessions = sessions
    app.state.models = models
    return app


async def _run(fn, *args):
    """Run blocking model code in the thread pool, so one slow turn does not stall other sessions."""
    from starlette.concurrency import run_in_threadpool

    return await run_in_threadpool(fn, *args)
