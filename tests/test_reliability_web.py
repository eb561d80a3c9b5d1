"""The web server under attack (issue 40): bodies bounded before they are held, a turn applied whole or not at all,
JSON depth and number size bounded, stalled connections closed. Each refusal is one JSON line naming what is wrong and
leaves the session exactly as it was.

Fast tests call the ASGI app directly (to see what it reads), through FastAPI's test client, or talk raw HTTP to a real
uvicorn server in a thread; the memory test runs a real server in its own process (slow)."""

from __future__ import annotations

import asyncio
import dataclasses
import json
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.robot import Models, Robot, RobotConfig
from irobotics.apps.server import BODY_TIMEOUT, COOKIE, MAX_AUDIO_BODY_BYTES, MAX_BODY_BYTES, MAX_JSON_DEPTH, MAX_JSON_NUMBER_CHARS, create_app
from irobotics.dialogue.chat import ChatTurn
from irobotics.dialogue.system import TalkTurn
from irobotics.errors import ConfigError
from tests.test_apps import AlwaysAsk, EchoChat, StubVQG, tag_styler

ROOT = Path(__file__).resolve().parent.parent


class StubTalk:
    """The served chit-chat's interface: it remembers what the person says in the session, then fails on "boom"
    (after it changed the session) and answers with a lone surrogate (which no JSON reply can carry) on "garble"."""

    def emotion(self, text: str) -> int:
        return 1 if "good" in text else 0

    def turn(self, session, text, style=None, phrases=None) -> TalkTurn:
        session.turns.append(("person", text))
        session.memory.observe(text)
        session.rng.random()
        if "boom" in text:
            raise RuntimeError("the ranker fell over")
        reply = "I heard \ud800 that" if "garble" in text else f"you said {text}"
        session.turns.append(("robot", reply))
        session.said.add(reply)
        return TalkTurn(ChatTurn(reply, "ranker", 1.0), None, self.emotion(text))


class NoTranscriber:
    def transcribe(self, wav, mode="qa"):  # pragma: no cover - the bodies of these tests never reach it
        raise AssertionError("the body should have been refused before speech to text")


@pytest.fixture(scope="module")
def kb():
    return KnowledgeBase.load()


@pytest.fixture(scope="module")
def models(kb):
    return Models(EchoChat(), tag_styler, lambda t: np.full(len(t), 0.5), AlwaysAsk(), StubVQG(), None, kb, None, "echo",
                  talk=StubTalk())


@pytest.fixture(scope="module")
def app(models):
    # the policy acts (and asks its question) before each turn: a failing turn has changed a lot before it fails
    return create_app(RobotConfig(policy_on=True, steps_per_turn=2), models=models, seed=0, transcriber=NoTranscriber())


def client(app) -> TestClient:
    return TestClient(app, base_url="http://127.0.0.1")


def fingerprint(app, sid: str) -> dict:
    """Everything of a session a turn could change."""
    sess = app.state.sessions[sid]
    r = sess.robot
    st = r.body.state
    return {"state": {f.name: getattr(st, f.name).tolist() for f in dataclasses.fields(st)}, "steps": r.body.steps,
            "last_action": r.body.last_action, "body": r.body.snapshot(), "history": [h.text for h in r.history],
            "turns": list(r.session.turns), "facts": [(f.slot, f.value) for f in r.session.memory.facts],
            "heard": r.session.memory.heard, "said": sorted(r.session.said), "rng": r.session.rng.bit_generator.state,
            "question": r.question, "asks": r.asks, "camera": (r.camera.count, r.camera.asked, r.camera.frame.index),
            "context": (r.context.mood, r.context.last_topic), "present": r.person_present, "last_turn": sess.last_turn,
            "sounds": list(sess.sounds), "stored": app.state.audio.bytes, "asks_spoken": sess.asks_spoken}


def session_with_a_turn(app) -> tuple[TestClient, str]:
    c = client(app)
    r = c.post("/api/say", json={"text": "my name is Ada and I have a dog", "mode": "chitchat"})
    assert r.status_code == 200, r.text
    return c, c.cookies[COOKIE]


# -- 1. bodies are bounded before they are held -----------------------------------------------------------------
def asgi(app, method: str, path: str, headers: dict[str, str], chunks=None) -> tuple[int, dict, dict, int]:
    """Call the ASGI app directly: ``chunks`` (an iterator of body pieces, more to come after each) feeds ``receive``.
    Returns the status, the response headers, the JSON body and how many body bytes the app took from ``receive``."""
    taken, out = [0], {}

    async def receive() -> dict:
        if chunks is None:
            raise AssertionError("the app read a body it should have refused from its headers")
        try:
            piece = next(chunks)
        except StopIteration:
            return {"type": "http.request", "body": b"", "more_body": False}
        taken[0] += len(piece)
        return {"type": "http.request", "body": piece, "more_body": True}

    async def send(message: dict) -> None:
        if message["type"] == "http.response.start":
            out["status"] = message["status"]
            out["headers"] = {k.decode().lower(): v.decode() for k, v in message["headers"]}
        elif message["type"] == "http.response.body":
            out["body"] = out.get("body", b"") + message.get("body", b"")

    scope = {"type": "http", "asgi": {"version": "3.0", "spec_version": "2.4"}, "http_version": "1.1", "method": method,
             "scheme": "http", "path": path, "raw_path": path.encode(), "query_string": b"", "root_path": "",
             "headers": [(k.lower().encode(), v.encode()) for k, v in headers.items()], "client": ("127.0.0.1", 5000),
             "server": ("127.0.0.1", 8000), "state": {}}
    asyncio.run(app(scope, receive, send))
    return out["status"], out["headers"], json.loads(out["body"]), taken[0]


def zeros(size: int):
    while True:
        yield bytes(size)


def test_content_length_over_the_limit_is_refused_before_a_byte_is_read(app):
    status, headers, body, taken = asgi(app, "POST", "/api/say", {"content-type": "application/json",
                                                                  "content-length": str(10 * 10**9)})
    assert status == 413 and taken == 0
    assert body == {"error": f"body: 10000000000 bytes is over the limit of {MAX_BODY_BYTES}"}
    assert headers["connection"] == "close" and "default-src 'self'" in headers["content-security-policy"]
    status, headers, body, taken = asgi(app, "POST", "/api/listen", {"content-type": "audio/wav",
                                                                     "content-length": str(MAX_AUDIO_BODY_BYTES + 1)})
    assert status == 413 and taken == 0 and body["error"].endswith(f"over the limit of {MAX_AUDIO_BODY_BYTES}")
    assert headers["connection"] == "close"


@pytest.mark.parametrize("path,ctype,limit", [("/api/say", "application/json", MAX_BODY_BYTES),
                                              ("/api/policy", "application/json", MAX_BODY_BYTES),
                                              ("/api/listen", "audio/wav", MAX_AUDIO_BODY_BYTES)])
def test_a_chunked_body_is_cut_at_the_limit_while_it_is_read(app, path, ctype, limit):
    piece = 16 * 1024 if limit == MAX_BODY_BYTES else 256 * 1024
    status, headers, body, taken = asgi(app, "POST", path, {"content-type": ctype, "transfer-encoding": "chunked"},
                                        zeros(piece))  # an endless body
    assert status == 413 and headers["connection"] == "close"
    assert limit < taken <= limit + piece  # read no further than the piece that crossed the limit
    assert body == {"error": f"body: over the limit of {limit} bytes (cut after {taken} bytes)"}


def test_a_response_before_the_body_is_read_closes_the_connection(app):
    """A route that reads no body (or refuses before reading it) must not leave the server reading what follows."""
    status, headers, _, taken = asgi(app, "GET", "/api/info", {"content-length": "60000"}, zeros(1000))
    assert status == 200 and taken == 0 and headers["connection"] == "close"
    status, headers, _, _ = asgi(app, "POST", "/api/say", {"content-type": "text/plain", "content-length": "100"},
                                 zeros(100))
    assert status == 415 and headers["connection"] == "close"
    # a normal request keeps its connection
    status, headers, body, _ = asgi(app, "GET", "/api/info", {})
    assert status == 200 and "connection" not in headers and body["max_text_chars"] == 1000


def test_a_refused_body_changes_nothing(app):
    c, sid = session_with_a_turn(app)
    before = fingerprint(app, sid)
    r = c.post("/api/say", content=b'{"text": "' + b"x" * 70_000 + b'"}', headers={"content-type": "application/json"})
    assert r.status_code == 413 and r.json() == {"error": f"body: 70012 bytes is over the limit of {MAX_BODY_BYTES}"}
    assert fingerprint(app, sid) == before


# -- 2. text that cannot be encoded; a turn is applied whole or not at all ----------------------------------------
@pytest.mark.parametrize("raw,where,code", [(b'{"text": "\\ud800"}', 1, "D800"),
                                            (b'{"text": "hi \\udfff there", "mode": "qa"}', 4, "DFFF"),
                                            (b'{"text": "a\\udbff\\udbffb"}', 2, "DBFF")])
def test_a_lone_surrogate_is_a_400_naming_text_and_changes_nothing(app, raw, where, code):
    c, sid = session_with_a_turn(app)
    before = fingerprint(app, sid)
    r = c.post("/api/say", content=raw, headers={"content-type": "application/json"})
    assert r.status_code == 400 and r.headers["content-type"] == "application/json"
    assert r.json() == {"error": f"text: character {where} is a lone surrogate U+{code}, not text; send Unicode characters"}
    assert fingerprint(app, sid) == before


def test_a_pair_of_surrogates_is_one_character_and_answered(app):
    r = client(app).post("/api/say", content=b'{"text": "hello \\ud83d\\ude00"}', headers={"content-type": "application/json"})
    assert r.status_code == 200 and r.json()["text"] == "hello \U0001F600"


def test_robot_turn_is_atomic_when_a_model_fails(models):
    robot = Robot(models, RobotConfig(policy_on=True, steps_per_turn=2), seed=3)
    robot.say("my name is Ada")
    before = (robot.body.snapshot(), robot.body.state.drives.tolist(), robot.body.steps, list(robot.session.turns),
              [(f.slot, f.value) for f in robot.session.memory.facts], robot.session.rng.bit_generator.state,
              [h.text for h in robot.history], robot.question, robot.asks, robot.camera.asked)
    with pytest.raises(RuntimeError, match="ranker fell over"):
        robot.say("boom, I have a cat called Tom")  # the policy acted, the body stepped, the memory heard of the cat
    after = (robot.body.snapshot(), robot.body.state.drives.tolist(), robot.body.steps, list(robot.session.turns),
             [(f.slot, f.value) for f in robot.session.memory.facts], robot.session.rng.bit_generator.state,
             [h.text for h in robot.history], robot.question, robot.asks, robot.camera.asked)
    assert after == before
    with pytest.raises(ConfigError, match="text: character 1 is a lone surrogate U\\+D800"):
        robot.say("\ud800")
    # and the robot goes on from where it was, as if the failed turn had never been
    twin = Robot(models, RobotConfig(policy_on=True, steps_per_turn=2), seed=3)
    twin.say("my name is Ada")
    assert robot.say("hello").to_dict() == twin.say("hello").to_dict()


@pytest.mark.parametrize("text,message", [
    ("boom goes the robot", "internal: the robot could not answer (RuntimeError); see the server log; nothing of the turn was kept"),
    ("garble please", "internal: the robot could not answer (UnicodeEncodeError); see the server log; nothing of the turn was kept"),
])
def test_a_failing_turn_answers_one_json_line_and_keeps_nothing(app, text, message):
    c, sid = session_with_a_turn(app)
    before = fingerprint(app, sid)
    assert before["asks"] > 0  # the policy did act in the first turn
    r = c.post("/api/say", json={"text": text, "mode": "chitchat"})
    assert r.status_code == 500 and r.json() == {"error": message}
    assert fingerprint(app, sid) == before
    assert c.post("/api/say", json={"text": "still there?"}).status_code == 200  # the session goes on


# -- 3. JSON depth and number size ---------------------------------------------------------------------------------
@pytest.mark.parametrize("raw,message", [
    ("[" * 3000 + "]" * 3000, f"body: JSON nested deeper than {MAX_JSON_DEPTH} levels"),
    ('{"text": "hi", "x": ' + "[" * 3000 + "]" * 3000 + "}", f"body: JSON nested deeper than {MAX_JSON_DEPTH} levels"),
    ('{"text": "hi", "x": ' + '{"a": ' * 30 + "1" + "}" * 30 + "}", f"body: JSON nested deeper than {MAX_JSON_DEPTH} levels"),
    ('{"text": "hi", "mode": ' + "9" * 5000 + "}",
     f"body: a JSON number of 5000 characters is over the limit of {MAX_JSON_NUMBER_CHARS}"),
    ('{"on": -' + "1" * 5000 + ".5e3}", f"body: a JSON number of 5005 characters is over the limit of {MAX_JSON_NUMBER_CHARS}"),
    ('{"text": "hi", "x": NaN}', "body: NaN is not a JSON value"),
    ('{"on": -Infinity}', "body: -Infinity is not a JSON value"),
])
def test_json_depth_and_number_size_are_bounded(app, raw, message):
    c, sid = session_with_a_turn(app)
    before = fingerprint(app, sid)
    for path in ("/api/say", "/api/policy"):
        r = c.post(path, content=raw.encode(), headers={"content-type": "application/json"})
        assert r.status_code == 400 and r.json() == {"error": message}
    assert fingerprint(app, sid) == before


@pytest.mark.parametrize("raw", ['"' + '\\"' * 32_000, '{"text": "' + '\\"[' * 21_000, '"\\' * 32_000, '["' * 32_000])
def test_the_depth_check_reads_a_hostile_body_in_linear_time(app, raw):
    """Escaped quotes that never close a string (a backtracking pattern takes seconds on 64 KB: quadratic)."""
    t0 = time.perf_counter()
    r = client(app).post("/api/say", content=raw.encode(), headers={"content-type": "application/json"})
    assert r.status_code == 400 and r.json()["error"].startswith("body: ") and time.perf_counter() - t0 < 1.0


def test_json_within_the_bounds_is_answered_as_before(app):
    c = client(app)
    brackets = "[{" * 400  # in a string: text, not nesting
    r = c.post("/api/say", content=json.dumps({"text": brackets, "mode": "chitchat"}).encode(),
               headers={"content-type": "application/json"})
    assert r.status_code == 200 and r.json()["text"] == brackets
    deep = "[" * (MAX_JSON_DEPTH - 1) + "1.5e3" + "]" * (MAX_JSON_DEPTH - 1)
    r = c.post("/api/say", content=('{"text": "hi", "x": ' + deep + ', "n": ' + "7" * MAX_JSON_NUMBER_CHARS + "}").encode(),
               headers={"content-type": "application/json"})
    assert r.status_code == 200 and r.json()["raw_reply"] == "you said hi"
    r = c.post("/api/policy", content=b'{"on": 1}', headers={"content-type": "application/json"})
    assert r.status_code == 400 and r.json() == {"error": "on: expected true or false, got 1"}


# -- 4. stalled connections are closed -----------------------------------------------------------------------------
@contextmanager
def live_server(app, keep_alive: float = 0.5, headers: float = 0.5):
    """``app`` under a real uvicorn on loopback, with the options ``python -m irobotics.apps.serve`` uses."""
    import uvicorn

    from irobotics.apps.serve import uvicorn_options

    server = uvicorn.Server(uvicorn.Config(app, **uvicorn_options(port=0, keep_alive_timeout=keep_alive,
                                                                  header_timeout=headers, log_level="warning")))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:
        assert time.monotonic() < deadline and thread.is_alive(), "uvicorn did not start"
        time.sleep(0.02)
    try:
        yield server.servers[0].sockets[0].getsockname()[1]
    finally:
        server.should_exit = True
        thread.join(10)


def read_until_closed(sock: socket.socket, limit: float = 5.0) -> tuple[bytes, float]:
    """Everything the server sends until it closes the connection, and when it closed (seconds from now)."""
    t0, data = time.monotonic(), b""
    sock.settimeout(limit)
    while True:
        try:
            piece = sock.recv(65536)
        except (ConnectionResetError, socket.timeout):
            break
        if not piece:
            break
        data += piece
    return data, time.monotonic() - t0


def json_of(response: bytes) -> tuple[int, dict]:
    head, _, body = response.partition(b"\r\n\r\n")
    return int(head.split()[1]), json.loads(body)


@pytest.fixture(scope="module")
def timed_app(models):
    return create_app(RobotConfig(), models=models, seed=0, stt=False, body_timeout=0.5)


def test_stalled_connections_are_closed(timed_app):
    with live_server(timed_app) as port:
        # a connection that sends nothing: closed (uvicorn alone keeps it for ever)
        s = socket.create_connection(("127.0.0.1", port))
        data, took = read_until_closed(s)
        assert data == b"" and 0.3 < took < 2.5
        # half a request's headers, then nothing: 408, closed
        s = socket.create_connection(("127.0.0.1", port))
        s.sendall(b"POST /api/say HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: appl")
        data, took = read_until_closed(s)
        assert json_of(data) == (408, {"error": "request: the request line and headers did not arrive within 0.5 s"})
        assert b"connection: close" in data.lower() and took < 2.5
        # a byte of headers now and then (each byte would restart uvicorn's keep-alive timer): closed all the same
        s = socket.create_connection(("127.0.0.1", port))
        t0, closed = time.monotonic(), False
        for ch in b"GET /api/info HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + b"a" * 100:
            try:
                s.send(bytes([ch]))
            except OSError:
                closed = True
                break
            s.settimeout(0.1)
            try:
                got = s.recv(4096)
            except socket.timeout:
                continue
            except OSError:
                got = b""
            assert got == b"" or got.startswith(b"HTTP/1.1 408"), got
            closed = True
            break
        assert closed and time.monotonic() - t0 < 2.5
        # whole headers, then the body too slowly: 408 naming the body, closed
        s = socket.create_connection(("127.0.0.1", port))
        s.sendall(b"POST /api/say HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                  b"Content-Length: 100\r\n\r\n{\"text\": \"")
        data, took = read_until_closed(s)
        assert json_of(data) == (408, {"error": "body: not received within 0.5 s (10 bytes arrived); send it faster"})
        assert b"connection: close" in data.lower() and took < 2.5
        # a kept-alive connection: a turn and a GET answered on it (each read whole: it stays open), then idle:
        # closed after the keep-alive timeout
        s = socket.create_connection(("127.0.0.1", port))
        body = b'{"text": "hello", "mode": "chitchat"}'
        for request in (b"POST /api/say HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                        b"Content-Length: %d\r\n\r\n%s" % (len(body), body),
                        b"GET /api/info HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"):
            s.sendall(request)
            s.settimeout(5)
            data = b""
            while b"\r\n\r\n" not in data:
                data += s.recv(65536)
            head, _, rest = data.partition(b"\r\n\r\n")
            assert head.startswith(b"HTTP/1.1 200") and b"connection: close" not in head.lower(), head
            length = int(next(line.split(b":")[1] for line in head.split(b"\r\n") if line.lower().startswith(b"content-length")))
            while len(rest) < length:
                rest += s.recv(65536)
            assert len(rest) == length and json.loads(rest)
        data, took = read_until_closed(s)
        assert data == b"" and 0.3 < took < 2.5


def test_server_timeouts_are_flags_with_defaults(monkeypatch):
    import uvicorn

    from irobotics.apps import serve
    from irobotics.apps.server import BodyLimit

    assert (serve.KEEP_ALIVE_TIMEOUT, serve.HEADER_TIMEOUT, serve.BODY_TIMEOUT) == (5.0, 10.0, BODY_TIMEOUT)
    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: seen.update(kw, app=app))
    monkeypatch.setattr("irobotics.apps.server.Models.load", classmethod(lambda cls, config=None: cls(
        EchoChat(), None, None, None, None, None, KnowledgeBase.load(), None, "echo")))
    serve.main(["--no-stt", "--keep-alive-timeout", "7", "--header-timeout", "3", "--body-timeout", "12"])
    assert seen["timeout_keep_alive"] == 7 and seen["http"].__name__ == "TimedH11Protocol"
    limit = next(m for m in seen["app"].user_middleware if m.cls is BodyLimit)
    assert limit.kwargs["timeout"] == 12
    for flag in ("--keep-alive-timeout", "--header-timeout", "--body-timeout"):
        for bad in ("0", "-1", "nan", "inf"):
            with pytest.raises(SystemExit):
                serve.main(["--no-stt", flag, bad])


# -- memory under three concurrent 400 MB uploads, a real server in its own process ----------------------------
SERVER = """
import sys, numpy as np, uvicorn
from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.robot import Models, RobotConfig
from irobotics.apps.serve import uvicorn_options
from irobotics.apps.server import create_app
from tests.test_apps import AlwaysAsk, EchoChat, StubVQG, tag_styler
from tests.test_reliability_web import NoTranscriber
models = Models(EchoChat(), tag_styler, lambda t: np.full(len(t), 0.5), AlwaysAsk(), StubVQG(), None, KnowledgeBase.load(),
                None, "echo")
app = create_app(RobotConfig(), models=models, seed=0, transcriber=NoTranscriber())
uvicorn.run(app, **uvicorn_options(port=int(sys.argv[1]), log_level="warning"))
"""


def rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS")) / 1024


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads the server's RSS from /proc")
def test_three_concurrent_400_mb_uploads_leave_the_server_memory_as_it_was():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen([sys.executable, "-c", SERVER, str(port)], cwd=ROOT)
    try:
        deadline = time.monotonic() + 120
        while True:
            assert proc.poll() is None and time.monotonic() < deadline, "the server did not start"
            try:
                socket.create_connection(("127.0.0.1", port), 0.5).close()
                break
            except OSError:
                time.sleep(0.2)
        time.sleep(0.5)
        before = rss_mb(proc.pid)
        total = 400 * 2**20
        uploads = {
            "say, Content-Length 10 GB": b"POST /api/say HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                                         b"Content-Length: 10000000000\r\n\r\n",
            "say, chunked": b"POST /api/say HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                            b"Transfer-Encoding: chunked\r\n\r\n",
            "listen, chunked": b"POST /api/listen HTTP/1.1\r\nHost: x\r\nContent-Type: audio/wav\r\n"
                               b"Transfer-Encoding: chunked\r\n\r\n",
        }
        results: dict[str, tuple[int, bytes]] = {}

        def upload(name: str, head: bytes) -> None:
            piece = bytes(2**20)
            data = piece if b"Content-Length" in head else b"100000\r\n" + piece + b"\r\n"
            sent, answer = 0, b""
            with socket.create_connection(("127.0.0.1", port)) as s:
                s.settimeout(20)
                try:
                    s.sendall(head)
                    while sent < total:
                        s.sendall(data)
                        sent += len(piece)
                except OSError:
                    pass  # the server closed the connection: the upload is cut
                try:
                    answer = s.recv(4096)
                except OSError:
                    pass
            results[name] = (sent, answer)

        threads = [threading.Thread(target=upload, args=item) for item in uploads.items()]
        for t in threads:
            t.start()
        peak = before
        while any(t.is_alive() for t in threads):
            peak = max(peak, rss_mb(proc.pid))
            time.sleep(0.01)
        for t in threads:
            t.join()
        time.sleep(0.5)
        after = rss_mb(proc.pid)
        print(f"server RSS before {before:.0f} MB, peak {peak:.0f} MB, after {after:.0f} MB; uploads {results}")
        assert peak - before < 50 and after - before < 50
        for name, (sent, answer) in results.items():
            assert sent < 100 * 2**20, f"{name}: the server read {sent} bytes of it"  # cut near the limit, not at 400 MB
            assert answer == b"" or answer.startswith(b"HTTP/1.1 413"), (name, answer[:80])
        with socket.create_connection(("127.0.0.1", port), 5) as s:  # and it still answers
            s.sendall(b"GET /api/info HTTP/1.1\r\nHost: x\r\n\r\n")
            assert s.recv(4096).startswith(b"HTTP/1.1 200")
    finally:
        proc.terminate()
        proc.wait(20)
