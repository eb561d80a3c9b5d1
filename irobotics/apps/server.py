"""The robot's touch-pad web app (Wu et al. 2019, Section III-C and Fig. 2: "a webpage is made for human to choose
different kinds of chatting, and it is shown on the touch pad mounted on the robot"; speech to text -> dialogue
manager -> QA bot or chit-chat -> text to speech): a FastAPI application over :class:`irobotics.apps.robot.Robot`,
one robot conversation per browser session.

HTTP API (the page itself uses it):

| route | does |
|---|---|
| ``GET /`` | the page (``static/index.html``; its CSS and JS under ``/static``, nothing from the network) |
| ``GET /api/info`` | modes, QA functions and their providers, the chit-chat model, speech in (``stt``, ``stt_engine``) and out (``tts``) |
| ``GET /api/state`` | drives, mood, policy toggle, the camera frame (PNG data URL), the robot's own question (``question``, |
| | ``asks``: how many it has asked, ``question_speech``: its spoken WAV) |
| ``POST /api/say`` | ``application/json`` ``{"text": str, "mode": "chitchat" or "qa"}`` -> the turn |
| | (:class:`~irobotics.apps.robot.Turn`): ``reply``, ``mode``, ``style``, ``mood``, ``drives``, the QA fields, ``audio`` / ``speech`` URLs |
| ``POST /api/listen?mode=qa`` | ``audio/wav`` body (a WAV file of what the person said) -> speech to text, then the turn of |
| | ``/api/say`` with ``heard`` (the transcript) and ``stt_seconds`` |
| ``POST /api/policy`` | ``{"on": bool}``: the published DDQN acts between turns, or the robot keeps still |
| ``POST /api/scene`` | the robot looks elsewhere (a new camera frame) |
| ``GET /api/audio/{id}.wav`` | a tune or a spoken reply (eSpeak NG, synthesized on first request) |

Sessions: a random ``irobotics_session`` cookie (HttpOnly, SameSite=Strict), or an ``X-Session-Id`` header for API
clients. A session lives until ``session_ttl`` seconds pass without a request from it; then, and for an id the server
does not hold (it restarted), a request gets **410** ``{"error": "session: your session expired ...", "expired":
true}``, its cookie is cleared and the next request starts a new session. At most ``max_sessions`` live at once: a new
person beyond that gets **503** (``Retry-After``), no live session is ever dropped for a newcomer. A session keeps its
robot's last ``max_history`` turns (without their photos and tunes). Sounds are kept in
one store of ``audio_bytes`` for all sessions (the oldest dropped first: a spoken reply is synthesized again, a tune
dropped answers 410).

Errors are ``{"error": "<field>: <what is wrong>"}`` and never touch the session: a turn is applied whole or not at
all (:meth:`irobotics.apps.robot.Robot.atomic`, the reply rendered before the turn is kept). 400 (bad JSON, JSON nested
deeper than :data:`MAX_JSON_DEPTH` or a number longer than :data:`MAX_JSON_NUMBER_CHARS`, missing or empty ``text``,
text that is no Unicode (a lone surrogate), an unknown ``mode``, a WAV without speech), 404 / 405 (no such route or
method), 408 (a body not received within ``body_timeout``), 410 (expired session or sound), 413 (more than
:data:`~irobotics.apps.robot.MAX_TEXT_CHARS` characters; a body over its limit: refused from its ``Content-Length``
before a byte of it is read, a chunked one cut while it is read, :class:`BodyLimit`), 415 (a body that is not
``application/json`` on the JSON routes or not ``audio/wav`` on ``/api/listen``), 503 (too many sessions; speech to
text not installed). A response sent before its request's body was read whole closes the connection. The page shows
every text with ``textContent`` (never as HTML) under a Content-Security-Policy of ``default-src 'self'``, so HTML or
script in what a person types is shown as typed.
"""

from __future__ import annotations

import json
import logging
import re
import secrets
import threading
import time
from collections import OrderedDict
from pathlib import Path
from typing import Any, Callable, Mapping

import anyio
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from starlette.exceptions import HTTPException as StarletteHTTPException

from irobotics.apps.qa import FUNCTIONS, LABELS, QABot
from irobotics.apps.robot import MAX_TEXT_CHARS, MODES, Models, Robot, RobotConfig, check_mode, check_text
from irobotics.apps.speech import synthesize, tts_available
from irobotics.errors import ConfigError

log = logging.getLogger(__name__)
STATIC = Path(__file__).parent / "static"
COOKIE = "irobotics_session"
MAX_BODY_BYTES = 64 * 1024
MAX_AUDIO_BODY_BYTES = 8 * 1024 * 1024  # 30 s of 48 kHz stereo 16-bit PCM fits
MAX_JSON_DEPTH = 20  # the API's bodies are one object deep
MAX_JSON_NUMBER_CHARS = 40  # a JSON number's characters (a float's 17 digits with sign and exponent fit)
BODY_TIMEOUT = 30.0  # seconds a request has for its whole body once its headers are in (8 MB at 280 KB/s)
SESSION_TTL = 30 * 60.0
MAX_SESSIONS = 5000
AUDIO_STORE_BYTES = 64 * 1024 * 1024
MAX_HISTORY = 20  # turns a session keeps (Robot.say keeps 50): 5,000 sessions stay within memory
PRESENCE_SECONDS = 60.0  # a person who spoke to the robot this recently counts as present (SHum)
WAV_TYPES = ("audio/wav", "audio/x-wav", "audio/wave", "audio/vnd.wave")
SECURITY_HEADERS = {
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:; media-src 'self' data: blob:; "
                               "object-src 'none'; base-uri 'none'; frame-ancestors 'none'",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
    "Cache-Control": "no-store",
}


class HTTPError(Exception):
    """A one-line error for the client: ``status`` and ``{"error": message}``."""

    def __init__(self, status: int, message: str, **extra):
        super().__init__(message)
        self.status, self.message, self.extra = status, message, extra


class AudioStore:
    """The sounds of every session in one byte budget (least recently used dropped first)."""

    def __init__(self, max_bytes: int = AUDIO_STORE_BYTES):
        self.max_bytes = int(max_bytes)
        self.items: OrderedDict[str, bytes] = OrderedDict()
        self.bytes = 0
        self.lock = threading.Lock()

    def put(self, key: str, wav: bytes) -> None:
        with self.lock:
            if key in self.items:
                self.bytes -= len(self.items.pop(key))
            self.items[key] = wav
            self.bytes += len(wav)
            while self.bytes > self.max_bytes and len(self.items) > 1:
                _, old = self.items.popitem(last=False)
                self.bytes -= len(old)

    def get(self, key: str) -> bytes | None:
        with self.lock:
            wav = self.items.get(key)
            if wav is not None:
                self.items.move_to_end(key)
            return wav

    def drop(self, keys) -> None:
        with self.lock:
            for k in keys:
                if k in self.items:
                    self.bytes -= len(self.items.pop(k))


class Session:
    """One person's robot, the sounds it made (ids; the bytes live in the :class:`AudioStore`) and its clock."""

    MAX_SOUNDS = 16

    def __init__(self, robot: Robot, sid: str, store: AudioStore, now: float):
        self.robot, self.sid, self.store = robot, sid, store
        self.last_tick = now
        self.last_seen = now
        self.last_turn: float | None = None
        self.sounds: OrderedDict[str, str | None] = OrderedDict()  # id -> the text to speak (None: a stored tune)
        self.asks_spoken = 0
        self.question_speech: str | None = None
        self.lock = threading.Lock()

    def add_sound(self, wav: bytes | None = None, text: str | None = None, key: str | None = None) -> str:
        key = key or secrets.token_urlsafe(9)
        self.sounds[key] = text
        if wav is not None:
            self.store.put(f"{self.sid}/{key}", wav)
        while len(self.sounds) > self.MAX_SOUNDS:
            old, _ = self.sounds.popitem(last=False)
            self.store.drop([f"{self.sid}/{old}"])
        return key

    def sound(self, key: str) -> bytes | None:
        """The WAV of one of this session's sounds; a spoken one is synthesized (again) when not stored."""
        if key not in self.sounds:
            raise HTTPError(404, f"audio: no sound {key!r} in this session")
        wav = self.store.get(f"{self.sid}/{key}")
        text = self.sounds[key]
        if wav is None and text is not None:
            wav = synthesize(text)
            if wav is None:
                raise HTTPError(503, "audio: text to speech is not available (install espeak-ng)")
            self.store.put(f"{self.sid}/{key}", wav)
        if wav is None:
            raise HTTPError(410, f"audio: sound {key!r} is no longer kept; ask again")
        return wav

    def close(self) -> None:
        self.store.drop([f"{self.sid}/{k}" for k in self.sounds])
        self.sounds.clear()

    def present(self, now: float) -> bool:
        return self.last_turn is not None and now - self.last_turn <= PRESENCE_SECONDS

    def tick(self, seconds: float, now: float) -> list[str]:
        """Let the policy act once per ``seconds`` of wall time since the last step (at most 30 steps at once)."""
        n = int((now - self.last_tick) / seconds)
        if n <= 0:
            return []
        self.last_tick += n * seconds
        if not self.robot.policy_on:
            return []
        self.robot.person_present = self.present(now)
        return self.robot.act(min(n, 30))

    def own_question(self) -> dict:
        """The robot's latest own question, its count and (once per new question) its spoken WAV's URL."""
        r = self.robot
        if r.asks != self.asks_spoken and r.question:
            self.asks_spoken = r.asks
            self.question_speech = f"/api/audio/{self.add_sound(text=r.question)}.wav" if tts_available() else None
        return {"asks": r.asks, "question_speech": self.question_speech if r.question else None}


class Sessions:
    """Live sessions by id (least recently seen first), expired by inactivity, bounded in number."""

    def __init__(self, make_robot: Callable[[], Robot], store: AudioStore, ttl: float = SESSION_TTL,
                 max_sessions: int = MAX_SESSIONS, clock: Callable[[], float] = time.monotonic, remember: int = 50_000):
        self.make_robot, self.store, self.ttl, self.max_sessions, self.clock = make_robot, store, float(ttl), int(max_sessions), clock
        self.live: OrderedDict[str, Session] = OrderedDict()
        self.expired: OrderedDict[str, float] = OrderedDict()  # ids that expired (bounded), to say so
        self.remember = remember
        self.lock = threading.Lock()

    def __len__(self) -> int:
        return len(self.live)

    def __getitem__(self, sid: str) -> Session:
        return self.live[sid]

    def __contains__(self, sid: str) -> bool:
        return sid in self.live

    def _expire(self, now: float) -> None:
        while self.live:
            sid, s = next(iter(self.live.items()))
            if now - s.last_seen <= self.ttl:
                break
            self.live.popitem(last=False)
            s.close()
            self.expired[sid] = s.last_seen
            while len(self.expired) > self.remember:
                self.expired.popitem(last=False)

    def get(self, sid: str | None) -> tuple[Session, bool]:
        """The session of ``sid`` (refreshed) or, without an id, a new one; ``HTTPError`` 410 for an expired or
        unknown id, 503 when ``max_sessions`` are live."""
        now = self.clock()
        with self.lock:
            self._expire(now)
            if sid:
                s = self.live.get(sid)
                if s is not None:
                    s.last_seen = now
                    self.live.move_to_end(sid)
                    return s, False
                minutes = f"{self.ttl / 60:g} minute{'s' if self.ttl != 60 else ''}"
                if sid in self.expired:
                    raise HTTPError(410, f"session: your session expired after {minutes} without a request; "
                                         "a new one starts with your next request", expired=True)
                raise HTTPError(410, "session: this server does not know your session (it restarted, or the session "
                                     f"expired after {minutes} without a request); a new one starts with your next request",
                                expired=True)
            if len(self.live) >= self.max_sessions:
                raise HTTPError(503, f"session: {self.max_sessions} people are talking to the robot; try again in a minute",
                                retry_after=60)
            new = secrets.token_urlsafe(18)
            s = Session(self.make_robot(), new, self.store, now)
            self.live[new] = s
            return s, True


class BodyLimit:
    """ASGI middleware that bounds every request body before the app holds it: a ``Content-Length`` over the route's
    limit (``limits`` by path, else ``default``) is answered 413 before a byte of the body is read; a body without one
    (chunked) is counted as it arrives and cut at the limit (413, raised from ``receive``); a body not in whole within
    ``timeout`` seconds of its headers gets 408. A response that starts before the request's body was read whole
    (refused, or a route that reads none) carries ``Connection: close``, so the server never reads the rest."""

    def __init__(self, app, limits: Mapping[str, int], default: int = MAX_BODY_BYTES, timeout: float = BODY_TIMEOUT):
        self.app, self.limits, self.default, self.timeout = app, dict(limits), int(default), float(timeout)

    async def __call__(self, scope, receive, send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        limit = self.limits.get(scope["path"], self.default)
        headers = {k.lower(): v for k, v in scope.get("headers", [])}
        declared = headers.get(b"content-length")
        if declared is not None:
            if not declared.strip().isdigit():
                await _send_error(send, 400, f"content-length: not a byte count: {declared[:40].decode('latin-1')!r}")
                return
            if int(declared) > limit:
                await _send_error(send, 413, f"body: {int(declared)} bytes is over the limit of {limit}")
                return
        chunked = b"chunked" in headers.get(b"transfer-encoding", b"").lower()
        state = {"done": not (chunked or (declared is not None and int(declared) > 0)), "size": 0}
        deadline = anyio.current_time() + self.timeout

        async def limited() -> dict:
            if state["done"]:
                return await receive()
            msg = None
            with anyio.move_on_after(max(deadline - anyio.current_time(), 0.0)):
                msg = await receive()
            if msg is None:
                raise HTTPError(408, f"body: not received within {self.timeout:g} s ({state['size']} bytes arrived); "
                                     "send it faster")
            if msg["type"] == "http.request":
                state["size"] += len(msg.get("body", b""))
                if state["size"] > limit:
                    raise HTTPError(413, f"body: over the limit of {limit} bytes (cut after {state['size']} bytes)")
                state["done"] = not msg.get("more_body", False)
            else:
                state["done"] = True
            return msg

        async def closing(message: dict) -> None:
            if message["type"] == "http.response.start" and not state["done"]:
                message = {**message, "headers": [*message.get("headers", []), (b"connection", b"close")]}
            await send(message)

        await self.app(scope, limited, closing)


async def _send_error(send, status: int, message: str) -> None:
    """A one-line JSON error sent straight through ASGI (the body unread: the connection closes after it)."""
    body = json.dumps({"error": message}, ensure_ascii=False, separators=(",", ":")).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode()),
                            (b"connection", b"close")]})
    await send({"type": "http.response.body", "body": body})


# a string (its closing quote optional, so an unclosed one ends the text and the match never backtracks: linear time)
# or a bracket
_JSON_TOKEN = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"?|[\[{\]}]', re.S)


def _json_too_deep(text: str, limit: int = MAX_JSON_DEPTH) -> bool:
    """Do the arrays and objects of ``text`` (its strings left out) nest deeper than ``limit``? One pass, no recursion."""
    depth = 0
    for m in _JSON_TOKEN.finditer(text):
        c = m.group()[0]
        if c in "[{":
            depth += 1
            if depth > limit:
                return True
        elif c in "]}":
            depth -= 1
    return False


def _json_number(kind: Callable[[str], Any]) -> Callable[[str], Any]:
    def parse(s: str) -> Any:
        if len(s) > MAX_JSON_NUMBER_CHARS:
            raise HTTPError(400, f"body: a JSON number of {len(s)} characters is over the limit of {MAX_JSON_NUMBER_CHARS}")
        return kind(s)
    return parse


def _json_constant(name: str) -> Any:
    raise HTTPError(400, f"body: {name} is not a JSON value")


def _content_type(request: Request) -> str:
    return request.headers.get("content-type", "").split(";")[0].strip().lower()


async def _read_body(request: Request, limit: int) -> bytes:
    declared = request.headers.get("content-length")
    if declared and declared.isdigit() and int(declared) > limit:
        raise HTTPError(413, f"body: {int(declared)} bytes is over the limit of {limit}")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise HTTPError(413, f"body: {size} bytes is over the limit of {limit}" if declared is None else
                            f"body: over the limit of {limit} bytes")
        chunks.append(chunk)
    return b"".join(chunks)


async def _json_body(request: Request) -> dict:
    """The request's JSON object; an ``HTTPError`` naming the body's problem."""
    ctype = _content_type(request)
    if ctype != "application/json":
        raise HTTPError(415, f"content-type: expected application/json, got {ctype or 'none'!r}")
    raw = await _read_body(request, MAX_BODY_BYTES)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise HTTPError(400, f"body: not UTF-8 (byte {exc.start}); send UTF-8 JSON") from exc
    if _json_too_deep(text):
        raise HTTPError(400, f"body: JSON nested deeper than {MAX_JSON_DEPTH} levels")
    try:
        data = json.loads(text, parse_int=_json_number(int), parse_float=_json_number(float),
                          parse_constant=_json_constant) if text.strip() else {}
    except json.JSONDecodeError as exc:
        raise HTTPError(400, f"body: not valid JSON ({exc.msg} at character {exc.pos})") from exc
    except RecursionError as exc:  # not reached after _json_too_deep; kept so no depth ever answers 500
        raise HTTPError(400, f"body: JSON nested deeper than {MAX_JSON_DEPTH} levels") from exc
    if not isinstance(data, dict):
        raise HTTPError(400, f"body: expected a JSON object, got {type(data).__name__}")
    return data


def _status_of(exc: ConfigError) -> int:
    return 413 if "over the limit" in str(exc) else 400


def create_app(config: RobotConfig | None = None, models: Models | None = None, max_sessions: int = MAX_SESSIONS,
               seed: int | None = None, session_ttl: float = SESSION_TTL, audio_bytes: int = AUDIO_STORE_BYTES,
               transcriber: Any = None, stt: bool = True, clock: Callable[[], float] = time.monotonic,
               max_history: int = MAX_HISTORY, body_timeout: float = BODY_TIMEOUT) -> FastAPI:
    """The web app; ``models`` (else loaded from ``config``) are shared by every session. ``seed`` fixes the robots'
    seeds (session k gets ``seed + k``); by default each session draws its own. ``transcriber`` (an object with
    ``transcribe(wav_bytes, mode)``; by default :func:`irobotics.apps.stt.shared_transcriber`, built on first use)
    serves ``/api/listen``; ``stt=False`` turns speech in off; a session's robot keeps its last ``max_history`` turns;
    a request's body must be in within ``body_timeout`` seconds of its headers (:class:`BodyLimit`).
    ``clock`` (seconds) is for tests."""
    config = config or RobotConfig()
    models = models or Models.load(config)
    app = FastAPI(title="irobotics: talk to the robot", docs_url=None, redoc_url=None, openapi_url=None)
    counter = [0]
    counter_lock = threading.Lock()

    def make_robot() -> Robot:
        with counter_lock:
            s = seed + counter[0] if seed is not None else secrets.randbelow(2**31)
            counter[0] += 1
        return Robot(models, config, seed=s)

    store = AudioStore(audio_bytes)
    sessions = Sessions(make_robot, store, session_ttl, max_sessions, clock)
    providers = {f: type(p).__name__ for f, p in QABot(models.kb, models.classifier, config.providers).providers.items()}
    stt_engine = getattr(transcriber, "engine", None)
    if stt and transcriber is None:
        from irobotics.apps.stt import default_engine, stt_available

        stt_engine = default_engine()
        stt_ok, stt_reason = stt_available(stt_engine)
    else:
        stt_ok, stt_reason = (True, None) if stt else (False, "speech to text is turned off on this server")
    stt_box: dict[str, Any] = {"t": transcriber}
    stt_lock = threading.Lock()

    def get_transcriber():
        with stt_lock:
            if stt_box["t"] is None:
                from irobotics.apps.stt import shared_transcriber

                stt_box["t"] = shared_transcriber()
            return stt_box["t"]

    def session_of(request: Request) -> tuple[Session, bool]:
        return sessions.get(request.headers.get("x-session-id") or request.cookies.get(COOKIE))

    def respond(payload: Any, sess: Session, new: bool, status: int = 200) -> JSONResponse:
        resp = payload if isinstance(payload, Response) else JSONResponse(payload, status_code=status)
        if new:
            resp.set_cookie(COOKIE, sess.sid, httponly=True, samesite="strict", max_age=12 * 3600)
        resp.headers["X-Session-Id"] = sess.sid
        return resp

    @app.exception_handler(HTTPError)
    async def http_error(request: Request, exc: HTTPError) -> JSONResponse:
        resp = JSONResponse({"error": exc.message, **{k: v for k, v in exc.extra.items() if k != "retry_after"}},
                            status_code=exc.status)
        if exc.extra.get("expired"):
            resp.delete_cookie(COOKIE, httponly=True, samesite="strict")
        if "retry_after" in exc.extra:
            resp.headers["Retry-After"] = str(exc.extra["retry_after"])
        return resp

    @app.exception_handler(StarletteHTTPException)
    async def starlette_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        if exc.status_code == 404:
            msg = f"path: no such page or route {request.url.path!r}"
        elif exc.status_code == 405:
            msg = f"method: {request.method} is not allowed on {request.url.path}"
        else:
            msg = f"request: {exc.detail}"
        return JSONResponse({"error": msg}, status_code=exc.status_code, headers=getattr(exc, "headers", None))

    @app.exception_handler(Exception)
    async def internal_error(request: Request, exc: Exception) -> JSONResponse:
        log.exception("%s %s failed", request.method, request.url.path)
        return JSONResponse({"error": f"internal: {type(exc).__name__}; see the server log"}, status_code=500)

    @app.exception_handler(RequestValidationError)
    async def validation_error(request: Request, exc: RequestValidationError) -> JSONResponse:
        e = (exc.errors() or [{}])[0]
        where = ".".join(str(x) for x in e.get("loc", ())[1:]) or "request"
        return JSONResponse({"error": f"{where}: {e.get('msg', 'invalid')}"}, status_code=400)

    # inside the middleware below, so its refusals get the security headers too
    app.add_middleware(BodyLimit, limits={"/api/listen": MAX_AUDIO_BODY_BYTES}, default=MAX_BODY_BYTES,
                       timeout=body_timeout)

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
                "policy_available": models.policy is not None, "tts": tts_available(), "stt": stt_ok,
                "stt_engine": stt_engine if stt_ok else None, "stt_reason": stt_reason, "max_text_chars": MAX_TEXT_CHARS, "session_minutes": session_ttl / 60,
                "tick_seconds": config.tick_seconds}

    @app.get("/api/state")
    def state(request: Request) -> JSONResponse:
        sess, new = session_of(request)
        with sess.lock:
            acted = sess.tick(config.tick_seconds, clock())
            return respond({**sess.robot.state(), "acted": acted, **sess.own_question()}, sess, new)

    def turn_reply(sess: Session, text: str, mode: str, extra: dict | None = None) -> JSONResponse:
        """Run the turn (``Robot.say``) and render its JSON; a ``ConfigError`` for bad input, ``HTTPError`` 500 on a
        failure. Atomic: the reply is rendered before anything of the turn is kept, and a failure anywhere leaves the
        robot and the session as they were (:meth:`Robot.atomic`)."""
        text, mode = check_text(text), check_mode(mode)
        now = clock()
        with sess.lock:
            last_turn = sess.last_turn
            try:
                with sess.robot.atomic():
                    sess.last_turn = now
                    sess.robot.person_present = True
                    turn = sess.robot.say(text, mode)
                    out = turn.to_dict()
                    sounds = {}  # url key -> (wav, text), stored once the reply is rendered
                    if turn.wav is not None:
                        sounds["audio"] = (secrets.token_urlsafe(9), turn.wav, None)
                    if tts_available():
                        sounds["speech"] = (secrets.token_urlsafe(9), None, turn.reply)
                        if turn.question:  # asked by the policy's steps before this turn
                            sounds["question_speech"] = (secrets.token_urlsafe(9), None, turn.question)
                    elif turn.question:
                        out["question_speech"] = None
                    out["speech"] = None
                    out.update({k: f"/api/audio/{key}.wav" for k, (key, _, _) in sounds.items()})
                    out["asks"] = sess.robot.asks
                    resp = JSONResponse({**out, **(extra or {})})  # rendered here: a reply that cannot be sent fails the turn
            except ConfigError:
                sess.last_turn = last_turn
                raise
            except Exception as exc:  # noqa: BLE001 - a model failing must not take the page down
                sess.last_turn = last_turn
                log.exception("turn failed: %r (%s)", text[:80], mode)
                raise HTTPError(500, f"internal: the robot could not answer ({type(exc).__name__}); see the server log;"
                                     " nothing of the turn was kept") from exc
            # the turn is kept: nothing below can fail
            sess.last_tick = clock()
            for key, wav, said in sounds.values():
                sess.add_sound(wav=wav, text=said, key=key)
            if turn.question:
                sess.asks_spoken = sess.robot.asks
            # the history keeps the words, not the media (a photo's PNG, a tune's WAV), and its last turns: sessions stay small
            turn.image, turn.wav = None, None
            del sess.robot.history[:-max_history]
            return resp

    @app.post("/api/say")
    async def say(request: Request) -> JSONResponse:
        data = await _json_body(request)
        if "text" not in data:
            raise HTTPError(400, "text: missing; send {\"text\": ..., \"mode\": \"chitchat\" | \"qa\"}")
        text, mode = data["text"], data.get("mode", "chitchat")
        sess, new = session_of(request)
        try:
            out = await _run(turn_reply, sess, text, mode)
        except ConfigError as exc:
            return respond({"error": str(exc)}, sess, new, _status_of(exc))
        return respond(out, sess, new)

    @app.post("/api/listen")
    async def listen(request: Request, mode: str = "chitchat") -> JSONResponse:
        ctype = _content_type(request)
        if ctype not in WAV_TYPES:
            raise HTTPError(415, f"content-type: expected audio/wav (a WAV file), got {ctype or 'none'!r}")
        try:
            mode = check_mode(mode)
        except ConfigError as exc:
            raise HTTPError(400, str(exc)) from exc
        if not stt_ok:
            raise HTTPError(503, f"stt: {stt_reason}")
        wav = await _read_body(request, MAX_AUDIO_BODY_BYTES)
        sess, new = session_of(request)
        try:
            heard = await _run(lambda: get_transcriber().transcribe(wav, mode))
        except ConfigError as exc:
            return respond({"error": str(exc)}, sess, new, _status_of(exc))
        except Exception as exc:  # noqa: BLE001 - a recognizer failing must not take the page down
            log.exception("speech to text failed on %d bytes", len(wav))
            return respond({"error": f"stt: the recognizer failed ({type(exc).__name__}); see the server log"}, sess, new, 500)
        if not heard.text.strip():
            return respond({"error": f"audio: no words recognized in {heard.seconds:.1f} s of sound; speak closer to the "
                                     "microphone or type", "heard": ""}, sess, new, 400)
        try:
            out = await _run(turn_reply, sess, heard.text, mode,
                             {"heard": heard.text, "audio_seconds": round(heard.seconds, 3),
                              "stt_seconds": round(heard.decode_seconds, 3)})
        except ConfigError as exc:
            return respond({"error": str(exc), "heard": heard.text}, sess, new, _status_of(exc))
        return respond(out, sess, new)

    @app.post("/api/policy")
    async def policy(request: Request) -> JSONResponse:
        data = await _json_body(request)
        on = data.get("on")
        if not isinstance(on, bool):
            raise HTTPError(400, f"on: expected true or false, got {on!r}")
        sess, new = session_of(request)
        with sess.lock:
            try:
                sess.robot.set_policy(on)
            except ConfigError as exc:
                return respond({"error": str(exc)}, sess, new, 400)
            sess.last_tick = clock()
            return respond({"policy_on": sess.robot.policy_on}, sess, new)

    @app.post("/api/scene")
    def scene(request: Request) -> JSONResponse:
        sess, new = session_of(request)
        with sess.lock:
            sess.robot.look_elsewhere()
            return respond({**sess.robot.state(), **sess.own_question()}, sess, new)

    @app.get("/api/audio/{key}.wav")
    def audio(key: str, request: Request) -> Response:
        sess, new = session_of(request)
        with sess.lock:
            wav = sess.sound(key)
        return Response(wav, media_type="audio/wav")

    app.state.sessions = sessions
    app.state.audio = store
    app.state.models = models
    return app


async def _run(fn, *args):
    """Run blocking model code in the thread pool, so one slow turn does not stall other sessions."""
    from starlette.concurrency import run_in_threadpool

    return await run_in_threadpool(fn, *args)
