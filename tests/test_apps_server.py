"""The touch-pad web app's HTTP API (irobotics.apps.server): sessions and their expiry, bad input and content types,
speech in (/api/listen) and out, the robot's own questions, local assets, loopback default."""

from __future__ import annotations

import io
import re
import shutil
import threading
import wave
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.robot import Models, RobotConfig
from irobotics.apps.server import COOKIE, STATIC, create_app
from irobotics.apps.stt import Transcript, wav16
from tests.test_apps import AlwaysAsk, EchoChat, StubVQG, tag_styler

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def models():
    return Models(EchoChat(), tag_styler, lambda t: np.full(len(t), 0.5), AlwaysAsk(), StubVQG(), None, KnowledgeBase.load(),
                  None, "echo")


class FakeTranscriber:
    """Hears the text written after the WAV's samples (tests of the route, not of the recognizer)."""

    def __init__(self):
        self.calls = []

    def transcribe(self, wav: bytes, mode: str = "qa") -> Transcript:
        from irobotics.apps.stt import read_wav

        pcm = read_wav(wav)
        self.calls.append(mode)
        return Transcript(SAID.get(len(pcm), ""), len(pcm) / 16000, 0.01)


SAID: dict[int, str] = {}


def spoken(text: str, seconds: float = 1.0) -> bytes:
    """A WAV of noise whose length stands for ``text`` with the FakeTranscriber."""
    n = int(16000 * seconds) + len(SAID)
    SAID[n] = text
    return wav16(np.random.default_rng(n).normal(0, 0.1, n).clip(-1, 1))


@pytest.fixture(scope="module")
def app(models):
    return create_app(RobotConfig(steps_per_turn=1), models=models, seed=0, transcriber=FakeTranscriber())


def client(app) -> TestClient:
    return TestClient(app, base_url="http://127.0.0.1")


def test_page_and_its_assets_are_local(app):
    c = client(app)
    r = c.get("/")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert "default-src 'self'" in r.headers["content-security-policy"] and r.headers["x-content-type-options"] == "nosniff"
    refs = re.findall(r'(?:src|href)="([^"]+)"', r.text)
    assert refs and all(u.startswith("/static/") for u in refs)
    for u in refs:
        assert c.get(u).status_code == 200
    for f in STATIC.iterdir():  # nothing is fetched from the network
        assert not re.search(r"https?://", f.read_text()), f


def test_say_answers_the_fields_of_the_api(app):
    c = client(app)
    r = c.post("/api/say", json={"text": "hello", "mode": "chitchat"})
    assert r.status_code == 200 and COOKIE in r.cookies
    t = r.json()
    assert {"reply", "mode", "style", "mood", "drives"} <= set(t) and t["mode"] == "chitchat"
    assert t["reply"] == f"{t['style'].capitalize()}: you said hello" and set(t["drives"]) == {
        "energy", "rest", "belonging", "esteem", "social interaction", "curiosity"}
    q = c.post("/api/say", json={"text": "play a happy tune", "mode": "qa"}).json()
    assert q["category"] == "music" and q["style"] is None and q["audio"].endswith(".wav")
    wav = c.get(q["audio"])
    assert wav.status_code == 200 and wav.headers["content-type"] == "audio/wav" and wav.content[:4] == b"RIFF"
    assert c.get("/api/audio/nothing.wav").status_code == 404
    assert client(app).get(q["audio"]).status_code == 404  # another session cannot fetch it


def test_concurrent_sessions_keep_separate_state(app):
    """Eight people at once, each in their own session: every one sees only their own turns and policy."""
    results, errors = {}, []

    def person(k: int) -> None:
        try:
            c = client(app)
            c.get("/api/state")
            if k % 2:
                assert c.post("/api/policy", json={"on": True}).json() == {"policy_on": True}
            turns = [c.post("/api/say", json={"text": f"person {k} turn {i}", "mode": "chitchat"}).json() for i in range(3)]
            results[k] = (c.cookies[COOKIE], turns, c.get("/api/state").json())
        except Exception as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=person, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert not errors and len(results) == 8
    assert len({sid for sid, _, _ in results.values()}) == 8
    for k, (sid, turns, state) in results.items():
        assert [t["raw_reply"] for t in turns] == [f"you said person {k} turn {i}" for i in range(3)]
        assert state["policy_on"] is bool(k % 2)
        robot = app.state.sessions[sid].robot
        assert [h.text for h in robot.history] == [f"person {k} turn {i}" for i in range(3)]
        # 3 chat turns, plus one policy step before each turn when the policy is on
        assert robot.body.steps == (6 if k % 2 else 3)
        assert all(t["actions"] == (["asking_question"] if k % 2 else []) for t in turns)


def test_session_id_header_for_api_clients(app):
    c = client(app)
    sid = c.post("/api/say", json={"text": "first"}).headers["x-session-id"]
    other = client(app)
    r = other.post("/api/say", json={"text": "second"}, headers={"X-Session-Id": sid})
    assert r.headers["x-session-id"] == sid
    assert [h.text for h in app.state.sessions[sid].robot.history] == ["first", "second"]


@pytest.mark.parametrize("body,status,message", [
    ({"text": ""}, 400, "text: empty"),
    ({"text": "   \n "}, 400, "text: empty"),
    ({"text": "x" * 10_000}, 413, "text: 10000 characters is over the limit of 1000"),
    ({"mode": "qa"}, 400, "text: missing"),
    ({"text": 42}, 400, "text: expected a string"),
    ({"text": "hi", "mode": "poetry"}, 400, "mode: unknown mode 'poetry'"),
    ([1, 2], 400, "body: expected a JSON object"),
])
def test_bad_input_gets_a_clear_reply_and_changes_nothing(app, body, status, message):
    c = client(app)
    c.post("/api/say", json={"text": "hello"})
    sid = c.cookies[COOKIE]
    before = app.state.sessions[sid].robot.body.snapshot()
    r = c.post("/api/say", json=body)
    assert r.status_code == status and message in r.json()["error"]
    robot = app.state.sessions[sid].robot
    assert len(robot.history) == 1 and robot.body.snapshot() == before


@pytest.mark.parametrize("raw,message", [(b"\xff\xfe{\"text\": \"hi\"}", "body: not UTF-8"), (b"{\"text\": ", "body: not valid JSON"),
                                         (b"x" * 70_000, "body: 70000 bytes is over the limit")])
def test_bodies_that_are_not_utf8_json(app, raw, message):
    r = client(app).post("/api/say", content=raw, headers={"content-type": "application/json"})
    assert r.status_code in (400, 413) and message in r.json()["error"]


def test_html_and_script_come_back_as_text(app):
    evil = '<script>alert(1)</script><img src=x onerror="alert(2)">'
    r = client(app).post("/api/say", json={"text": evil, "mode": "chitchat"})
    assert r.status_code == 200 and r.headers["content-type"] == "application/json"
    assert r.json()["text"] == evil  # JSON carries it verbatim; the page shows it with textContent
    js = (STATIC / "app.js").read_text()
    assert "innerHTML" not in js and "insertAdjacentHTML" not in js and "document.write" not in js


def test_policy_toggle_validation(app):
    c = client(app)
    assert c.post("/api/policy", json={"on": "yes"}).json()["error"] == "on: expected true or false, got 'yes'"
    assert c.post("/api/policy", json={"on": True}).json() == {"policy_on": True}
    assert c.get("/api/state").json()["policy_on"] is True


def test_info_lists_the_functions_and_a_replaced_provider(models):
    app = create_app(RobotConfig(providers={"weather": "tests.test_apps:FixedWeather"}), models=models)
    info = client(app).get("/api/info").json()
    assert len(info["functions"]) == 8 and info["providers"]["weather"] == "FixedWeather"
    assert info["providers"]["news"] == "NewsProvider" and info["stt"] is True and info["stt_reason"] is None
    from irobotics.apps.stt import default_engine

    assert info["stt_engine"] == default_engine() and info["stt_engine"] in ("whisper", "pocketsphinx")
    assert client(app).post("/api/say", json={"text": "weather in paris", "mode": "qa"}).json()["reply"] == "sunny in paris"
    off = client(create_app(models=models, stt=False))
    assert off.get("/api/info").json()["stt"] is False and off.get("/api/info").json()["stt_engine"] is None
    r = off.post("/api/listen", content=spoken("hello"), headers={"content-type": "audio/wav"})
    assert r.status_code == 503 and r.json()["error"].startswith("stt: speech to text is turned off")


class Clock:
    def __init__(self):
        self.t = 1000.0

    def __call__(self) -> float:
        return self.t


def test_sessions_expire_by_inactivity_with_a_clear_reply(models):
    clock = Clock()
    app = create_app(models=models, session_ttl=600, clock=clock, transcriber=FakeTranscriber())
    c = client(app)
    assert c.post("/api/say", json={"text": "hello"}).status_code == 200
    sid = c.cookies[COOKIE]
    for _ in range(150):  # other people come and go: nobody's session is replaced for them
        client(app).get("/api/state")
    clock.t += 599
    assert c.post("/api/say", json={"text": "still here"}).status_code == 200 and c.cookies[COOKIE] == sid
    clock.t += 601
    r = c.post("/api/say", json={"text": "are you there?"})
    assert r.status_code == 410 and r.json() == {
        "error": "session: your session expired after 10 minutes without a request; a new one starts with your next request",
        "expired": True}
    assert COOKIE not in c.cookies  # cleared: the next request starts a new session
    r = c.post("/api/say", json={"text": "hello again"})
    assert r.status_code == 200 and c.cookies[COOKIE] != sid
    assert [h.text for h in app.state.sessions[c.cookies[COOKIE]].robot.history] == ["hello again"]
    # an id the server never held (it restarted) is said too, never silently swapped
    r = client(app).get("/api/state", headers={"X-Session-Id": "not-a-session"})
    assert r.status_code == 410 and "does not know your session" in r.json()["error"]


def test_at_most_max_sessions_live_and_a_newcomer_is_told(models):
    clock = Clock()
    app = create_app(models=models, max_sessions=3, session_ttl=60, clock=clock)
    people = [client(app) for _ in range(3)]
    for c in people:
        assert c.get("/api/state").status_code == 200
    r = client(app).get("/api/state")
    assert r.status_code == 503 and r.headers["retry-after"] == "60" and "3 people are talking" in r.json()["error"]
    assert all(c.get("/api/state").status_code == 200 for c in people)  # none was dropped
    clock.t += 61
    assert client(app).get("/api/state").status_code == 200 and len(app.state.sessions) == 1


def test_content_types_and_error_bodies(app):
    c = client(app)
    r = c.post("/api/say", content=b'{"text": "hi"}', headers={"content-type": "text/plain"})
    assert r.status_code == 415 and r.json() == {"error": "content-type: expected application/json, got 'text/plain'"}
    r = c.post("/api/policy", content=b'{"on": true}', headers={"content-type": "application/x-www-form-urlencoded"})
    assert r.status_code == 415
    r = c.post("/api/listen", json={"text": "hi"})
    assert r.status_code == 415 and r.json()["error"] == "content-type: expected audio/wav (a WAV file), got 'application/json'"
    r = c.get("/api/nothing")
    assert r.status_code == 404 and r.json() == {"error": "path: no such page or route '/api/nothing'"}
    r = c.get("/api/say")
    assert r.status_code == 405 and r.json() == {"error": "method: GET is not allowed on /api/say"}
    r = c.post("/api/listen?mode=poetry", content=spoken("hi"), headers={"content-type": "audio/wav"})
    assert r.status_code == 400 and r.json()["error"].startswith("mode: unknown mode 'poetry'")


@pytest.mark.parametrize("body,status,message", [
    (b"not a wav file at all, just some text to fill forty-four bytes", 400, "audio: not a WAV file"),
    (b"RIFF\x00\x00\x00\x00WAVEjunkjunkjunkjunkjunkjunkjunkjunkjunk", 400, "audio: unreadable WAV"),
    (None, 400, "audio: 0.05 s is too short"),
    (b"x" * (8 * 1024 * 1024 + 1), 413, "body: 8388609 bytes is over the limit of 8388608"),
])
def test_listen_refuses_bad_audio_and_changes_nothing(app, body, status, message):
    c = client(app)
    c.post("/api/say", json={"text": "hello"})
    robot = app.state.sessions[c.cookies[COOKIE]].robot
    before = robot.body.snapshot()
    body = wav16(np.zeros(800)) if body is None else body
    r = c.post("/api/listen?mode=qa", content=body, headers={"content-type": "audio/wav"})
    assert r.status_code == status and r.json()["error"].startswith(message), r.json()
    assert len(robot.history) == 1 and robot.body.snapshot() == before


def test_listen_answers_as_say_does_with_what_it_heard(app):
    c = client(app)
    r = c.post("/api/listen?mode=qa", content=spoken("play a happy tune"), headers={"content-type": "audio/wav"})
    t = r.json()
    assert r.status_code == 200 and t["heard"] == "play a happy tune" and t["category"] == "music" and t["mode"] == "qa"
    assert t["audio"].endswith(".wav") and t["audio_seconds"] == pytest.approx(1.0, abs=0.01)
    r = c.post("/api/listen", content=spoken("nice to meet you"), headers={"content-type": "audio/x-wav"})
    assert r.json()["heard"] == "nice to meet you" and r.json()["mode"] == "chitchat" and r.json()["style"]
    robot = app.state.sessions[c.cookies[COOKIE]].robot
    assert [h.text for h in robot.history] == ["play a happy tune", "nice to meet you"] and robot.person_present
    r = c.post("/api/listen", content=spoken(""), headers={"content-type": "audio/wav"})
    assert r.status_code == 400 and r.json()["error"].startswith("audio: no words recognized in 1.0 s")


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng")
def test_spoken_reply_wav_header_gives_its_duration(app):
    c = client(app)
    t = c.post("/api/say", json={"text": "hello", "mode": "chitchat"}).json()
    wav = c.get(t["speech"]).content
    with wave.open(io.BytesIO(wav)) as w:
        n, rate, width = w.getnframes(), w.getframerate(), w.getsampwidth()
    assert n * width == len(wav) - 44 and 0.3 < n / rate < 5.0
    assert int.from_bytes(wav[4:8], "little") == len(wav) - 8


def test_audio_store_is_bounded_and_says_when_a_sound_is_gone(models):
    app = create_app(models=models, audio_bytes=100_000)
    c = client(app)
    urls = [c.post("/api/say", json={"text": "play a tune", "mode": "qa"}).json()["audio"] for _ in range(4)]
    assert app.state.audio.bytes <= 100_000 or len(app.state.audio.items) == 1
    assert c.get(urls[-1]).status_code == 200
    r = c.get(urls[0])
    assert r.status_code == 410 and r.json()["error"].endswith("is no longer kept; ask again")


def test_the_robots_own_question_reaches_the_state_with_its_speech(models):
    clock = Clock()
    app = create_app(RobotConfig(tick_seconds=2.0), models=models, seed=0, clock=clock)
    c = client(app)
    s = c.get("/api/state").json()
    assert s["asks"] == 0 and s["question"] is None and s["question_speech"] is None
    assert c.post("/api/policy", json={"on": True}).status_code == 200
    clock.t += 2.1
    s = c.get("/api/state").json()
    assert s["acted"] == ["asking_question"] and s["asks"] == 1 and s["question"]
    if shutil.which("espeak-ng"):
        assert s["question_speech"].endswith(".wav") and c.get(s["question_speech"]).content[:4] == b"RIFF"
    again = c.get("/api/state").json()  # no step due: the same question, the same sound
    assert again["asks"] == 1 and again["question_speech"] == s["question_speech"]
    clock.t += 4.1
    assert c.get("/api/state").json()["asks"] == 3


def test_a_person_who_spoke_counts_as_present_for_the_policy(models):
    clock = Clock()
    app = create_app(RobotConfig(tick_seconds=1.0, steps_per_turn=0), models=models, seed=0, clock=clock)
    c = client(app)
    c.post("/api/policy", json={"on": True})
    c.post("/api/say", json={"text": "hello"})
    robot = app.state.sessions[c.cookies[COOKIE]].robot
    for _ in range(40):  # the env alone would let the person leave (w.p. 0.06 a step)
        clock.t += 1.0
        c.get("/api/state")
        assert robot.body.state.human[0]
    clock.t += 120  # a minute after the last turn the env's own presence takes over again
    c.get("/api/state")
    assert not robot.person_present


def test_serve_binds_to_loopback_by_default(monkeypatch):
    import uvicorn

    from irobotics.apps import serve

    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: seen.update(kw))
    monkeypatch.setattr("irobotics.apps.server.Models.load", classmethod(lambda cls, config=None: cls(
        EchoChat(), None, None, None, None, None, KnowledgeBase.load(), None, "echo")))
    serve.main(["--port", "8123", "--no-stt"])
    assert seen["host"] == "127.0.0.1" and seen["port"] == 8123
    with pytest.raises(SystemExit):
        serve.main(["--provider", "weather"])


def test_serve_reads_a_robot_config(monkeypatch, tmp_path):
    import uvicorn

    from irobotics.apps import serve

    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: seen.update(app=app))
    monkeypatch.setattr("irobotics.apps.server.Models.load", classmethod(lambda cls, config=None: cls(
        EchoChat(), None, None, None, None, None, KnowledgeBase.load(), None, "echo")))
    cfg = tmp_path / "robot.yaml"
    cfg.write_text("providers:\n  weather: tests.test_apps:FixedWeather\nsteps_per_turn: 0\n")
    serve.main(["--config", str(cfg), "--provider", "news=tests.test_apps:FixedWeather", "--no-stt"])
    info = client(seen["app"]).get("/api/info").json()
    assert info["providers"]["weather"] == info["providers"]["news"] == "FixedWeather"
    cfg.write_text("colour: red\n")
    with pytest.raises(SystemExit):
        serve.main(["--config", str(cfg)])
    cfg.write_bytes(b"\xff\xfe")
    with pytest.raises(SystemExit):
        serve.main(["--config", str(cfg)])


def test_terminal_chat(monkeypatch, capsys):
    from irobotics.apps import chat, services

    def no_network(url, params=None, timeout=None):
        raise services.ServiceError("no network in the tests")

    monkeypatch.setattr(services, "fetch", no_network)

    monkeypatch.setattr("irobotics.apps.robot.Models.load", classmethod(lambda cls, config=None: cls(
        EchoChat(), tag_styler, None, None, None, None, KnowledgeBase.load(), None, "echo")))
    chat.main(["--say", "hello", "--say", "/qa", "--say", "any news today?", "--say", "/policy on", "--say", ""])
    out, err = capsys.readouterr()
    lines = out.splitlines()
    assert lines[0] in ("robot [positive]: Positive: you said hello", "robot [negative]: Negative: you said hello")
    assert "(mode: qa)" in out and "robot [news, offline]: I can't reach the news service right now." in out
    assert "error: policy: no policy checkpoint" in out and "error: text: empty" in err


def test_a_failing_model_gets_a_clear_500_and_the_server_goes_on():
    class Broken:
        def reply(self, texts):
            raise RuntimeError("boom")

    app = create_app(models=Models(Broken(), None, None, None, None, None, KnowledgeBase.load(), None, "broken"))
    c = client(app)
    r = c.post("/api/say", json={"text": "hello", "mode": "chitchat"})
    assert r.status_code == 500 and r.json()["error"].startswith("internal: the robot could not answer (RuntimeError)")
    assert c.post("/api/say", json={"text": "what time is it", "mode": "qa"}).status_code == 200

    class Deaf:
        def transcribe(self, wav, mode):
            raise OSError("the recognizer's worker died")

    app = create_app(models=Models(EchoChat(), None, None, None, None, None, KnowledgeBase.load(), None, "echo"),
                     transcriber=Deaf())
    r = client(app).post("/api/listen", content=spoken("hello"), headers={"content-type": "audio/wav"})
    assert r.status_code == 500 and r.json()["error"] == "stt: the recognizer failed (OSError); see the server log"


def test_terminal_chat_listens_to_a_wav_file(monkeypatch, capsys, tmp_path):
    from irobotics.apps import chat

    monkeypatch.setattr("irobotics.apps.robot.Models.load", classmethod(lambda cls, config=None: cls(
        EchoChat(), tag_styler, None, None, None, None, KnowledgeBase.load(), None, "echo")))
    fake = FakeTranscriber()
    monkeypatch.setattr("irobotics.apps.stt.shared_transcriber", lambda: fake)
    wav = tmp_path / "q.wav"
    wav.write_bytes(spoken("what time is it", 1.5))
    chat.main(["--mode", "qa", "--say", f"/listen {wav}", "--say", f"/listen {tmp_path / 'missing.wav'}", "--say", "/listen"])
    out, err = capsys.readouterr()
    assert "(heard: what time is it)" in out and "robot [time]: It is " in out and fake.calls == ["qa"]
    assert f"error: /listen {tmp_path / 'missing.wav'}: cannot read it (No such file or directory)" in err
    assert "error: /listen: name a WAV file" in err


def test_a_session_keeps_its_last_turns_without_their_media(models):
    app = create_app(models=models, max_history=3)
    c = client(app)
    for text in ("one", "two", "three", "take a photo", "five"):
        c.post("/api/say", json={"text": text, "mode": "qa" if "photo" in text else "chitchat"})
    history = app.state.sessions[c.cookies[COOKIE]].robot.history
    assert [h.text for h in history] == ["three", "take a photo", "five"]
    assert history[1].category == "photo" and history[1].image is None
