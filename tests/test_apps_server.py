"""The touch-pad web app's HTTP API (irobotics.apps.server): sessions, bad input, local assets, loopback default."""

from __future__ import annotations

import re
import threading
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.robot import Models, RobotConfig
from irobotics.apps.server import COOKIE, STATIC, create_app
from tests.test_apps import AlwaysAsk, EchoChat, StubVQG, tag_styler

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def models():
    return Models(EchoChat(), tag_styler, lambda t: np.full(len(t), 0.5), AlwaysAsk(), StubVQG(), None, KnowledgeBase.load(),
                  None, "echo")


@pytest.fixture(scope="module")
def app(models):
    return create_app(RobotConfig(steps_per_turn=1), models=models, seed=0)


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
    assert info["providers"]["news"] == "NewsProvider" and info["stt"] is False and info["stt_reason"]
    assert client(app).post("/api/say", json={"text": "weather in paris", "mode": "qa"}).json()["reply"] == "sunny in paris"


def test_old_sessions_are_dropped(models):
    app = create_app(models=models, max_sessions=3)
    for _ in range(5):
        client(app).get("/api/state")
    assert len(app.state.sessions) == 3


def test_serve_binds_to_loopback_by_default(monkeypatch):
    import uvicorn

    from irobotics.apps import serve

    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: seen.update(kw))
    monkeypatch.setattr("irobotics.apps.server.Models.load", classmethod(lambda cls, config=None: cls(
        EchoChat(), None, None, None, None, None, KnowledgeBase.load(), None, "echo")))
    serve.main(["--port", "8123"])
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
    serve.main(["--config", str(cfg), "--provider", "news=tests.test_apps:FixedWeather"])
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
