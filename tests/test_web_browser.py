"""End-to-end tests of the robot's touch-pad page in a real headless Chromium (Debian's chromium + chromedriver),
against ``python -m irobotics.apps.serve`` with the published models, at the pad's 1024 x 600.

Speech in: Chromium's fake microphone plays a WAV of a request spoken by eSpeak NG
(``--use-fake-device-for-media-stream --use-file-for-fake-audio-capture=FILE``); the page records it through its
AudioWorklet, sends the 16 kHz WAV to ``/api/listen`` and shows what it heard and the answer. The robot's own
question: a server whose policy acts every 0.25 s; the page shows the question in the conversation and speaks it.

The screenshot of the pad-sized page is kept at ``runs/web/pad_1024x600.png`` (and in the test's tmp dir).
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")

# slow: the module starts the server with every published model and Chromium (about 90 CPU-s on 2 cores); the
# server's own behaviour is in the fast set through its HTTP API (tests/test_apps_server.py)
pytestmark = [pytest.mark.skipif(CHROMIUM is None or DRIVER is None,
                                 reason="needs Debian's chromium and chromium-driver (make system-deps installs them)"),
              pytest.mark.slow]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dead_providers() -> str:
    """The web functions' services at a port nobody listens on: the page shows their offline answers, network or not."""
    dead = f"http://127.0.0.1:{free_port()}"
    return (f"providers:\n  weather: {{url: '{dead}/v1/forecast'}}\n  news: {{url: '{dead}/rss.xml', feeds: {{}}}}\n"
            f"  map: {{geocoder: '{dead}/search'}}\n")


def start_server(*args: str):
    port = free_port()
    env = dict(os.environ, PYTHONWARNINGS="ignore", OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "irobotics.apps.serve", "--port", str(port), "--seed", "0",
                             "--log-level", "warning", *args], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 90
    while True:
        try:
            urllib.request.urlopen(url + "/api/info", timeout=2).read()
            break
        except OSError:
            if proc.poll() is not None or time.monotonic() > deadline:
                proc.kill()
                raise RuntimeError(f"the server did not start:\n{proc.stdout.read().decode(errors='replace')[-3000:]}")
            time.sleep(0.2)
    return url, proc


def stop_server(proc) -> None:
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    cfg = tmp_path_factory.mktemp("web") / "robot.yaml"
    cfg.write_text(dead_providers())
    url, proc = start_server("--config", str(cfg))
    yield url
    stop_server(proc)


def make_browser(*extra: str):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1024,600",
              "--autoplay-policy=no-user-gesture-required", "--mute-audio", "--hide-scrollbars", *extra):
        opts.add_argument(a)
    drv = webdriver.Chrome(service=Service(DRIVER), options=opts)
    drv.set_window_size(1024, 600)
    return drv


@pytest.fixture(scope="module")
def browser():
    drv = make_browser()
    yield drv
    drv.quit()


def wait(drv, cond, timeout=15):
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(drv, timeout, poll_frequency=0.05).until(lambda d: cond(d))


def open_page(drv, url):
    drv.delete_all_cookies()
    drv.get(url + "/")
    wait(drv, lambda d: d.execute_script("return document.body.dataset.ready === '1'"))
    # the pad's viewport (the window is 1024 x 600 in headless mode; the viewport may be a little smaller)
    vw, vh = drv.execute_script("return [innerWidth, innerHeight]")
    if (vw, vh) != (1024, 600):
        drv.set_window_size(1024 + 1024 - vw, 600 + 600 - vh)


def robot_messages(drv):
    return drv.find_elements("css selector", "#log li.robot")


def send(drv, text):
    from selenium.webdriver.common.by import By

    n = len(robot_messages(drv))
    box = drv.find_element(By.ID, "text")
    box.clear()
    box.send_keys(text)
    drv.find_element(By.ID, "send").click()
    wait(drv, lambda d: len(robot_messages(d)) > n or d.find_elements(By.CSS_SELECTOR, "#log li.error"))
    return robot_messages(drv)[n]


def _drive_values(browser):
    """The drive bars' values read in one script call (the page re-renders the bars when the state arrives, so
    reading them element by element can meet a bar that was just replaced)."""
    return browser.execute_script(
        'return Array.from(document.querySelectorAll("#drives .drive-bar"), b => b.getAttribute("aria-valuenow"))')


def test_chitchat_reply_is_styled_and_the_mood_changes(server, browser, tmp_path):
    from selenium.webdriver.common.by import By

    open_page(browser, server)
    assert browser.find_element(By.ID, "mode-chitchat").get_attribute("aria-selected") == "true"
    assert not browser.find_element(By.ID, "chips").is_displayed()  # the QA shortcuts belong to the QA mode
    assert len(browser.find_elements(By.CSS_SELECTOR, "#drives .drive-bar")) == 6
    mood_before = browser.find_element(By.ID, "mood-value").text
    drives_before = _drive_values(browser)
    li = send(browser, "hello robot, how are you today?")
    assert li.get_attribute("data-mode") == "chitchat" and li.get_attribute("data-style") in ("positive", "negative")
    mood = browser.find_element(By.ID, "mood").text
    assert f"chit-chat · {li.get_attribute('data-style')} style · mood {mood}" in li.text and len(li.text.splitlines()[0]) > 0
    assert browser.find_element(By.ID, "mood").text in ("positive", "negative")
    if shutil.which("espeak-ng"):  # the page offers the spoken reply
        voice = li.find_element(By.CSS_SELECTOR, "button.voice")
        assert voice.is_displayed()
        url = browser.execute_script(
            "return fetch('/api/say', {method: 'POST', headers: {'Content-Type': 'application/json'},"
            " body: JSON.stringify({text: 'hello', mode: 'chitchat'})}).then(r => r.json()).then(t => t.speech)")
        size = browser.execute_script(f"return fetch('{url}').then(r => r.arrayBuffer()).then(b => b.byteLength)")
        assert size > 10_000
    assert browser.find_element(By.ID, "mood-value").text != mood_before
    v = float(browser.find_element(By.ID, "mood-bar").get_attribute("aria-valuenow"))
    assert browser.find_element(By.ID, "mood").text == ("positive" if v <= 0.44 else "negative")
    assert _drive_values(browser) != drives_before
    # the page fits the pad: no horizontal scrolling, the text box and the buttons are on screen
    assert browser.execute_script("return document.documentElement.scrollWidth <= innerWidth")
    for el_id in ("text", "send", "mode-qa", "policy"):
        r = browser.execute_script(f"return document.getElementById('{el_id}').getBoundingClientRect().toJSON()")
        assert r["bottom"] <= 600 and r["right"] <= 1024, el_id
    shot = ROOT / "runs" / "web" / "pad_1024x600.png"
    shot.parent.mkdir(parents=True, exist_ok=True)
    browser.save_screenshot(str(tmp_path / "pad_1024x600.png"))
    shutil.copy(tmp_path / "pad_1024x600.png", shot)
    assert shot.stat().st_size > 10_000


@pytest.mark.parametrize("question,category", [
    ("What time is it?", "time"), ("What is a social robot?", "information_retrieval"),
    ("What topics are related to robots?", "related_topics"), ("Take a photo", "photo"), ("Play some music", "music")])
def test_qa_offline_functions(server, browser, question, category):
    from selenium.webdriver.common.by import By

    if not browser.find_elements(By.ID, "log") or browser.execute_script("return document.body.dataset.mode") != "qa":
        open_page(browser, server)
        browser.find_element(By.ID, "mode-qa").click()
        assert browser.find_element(By.ID, "chips").is_displayed()
    chip = browser.find_element(By.CSS_SELECTOR, f'.chip[data-text="{question}"]')
    n = len(robot_messages(browser))
    chip.click()
    wait(browser, lambda d: len(robot_messages(d)) > n)
    li = robot_messages(browser)[n]
    assert li.get_attribute("data-category") == category and "offline" not in li.get_attribute("class")
    text = li.text
    if category == "time":
        assert text.startswith("It is ") and time.strftime("%Y") in text
    elif category == "information_retrieval":
        assert "social robot interacts with people" in text
    elif category == "related_topics":
        assert text.startswith("Topics related to robot:")
    elif category == "photo":
        img = li.find_element(By.TAG_NAME, "img")
        assert text.startswith("I see a ") and img.get_attribute("src").startswith("data:image/png")
        assert browser.execute_script("return arguments[0].complete && arguments[0].naturalWidth", img) == 256
    elif category == "music":
        au = li.find_element(By.TAG_NAME, "audio")
        assert au.get_attribute("src").endswith(".wav")
        wait(browser, lambda d: d.execute_script("return arguments[0].readyState >= 1 && arguments[0].duration", au))
        assert 1.5 < browser.execute_script("return arguments[0].duration", au) < 2.5


@pytest.mark.parametrize("question", ["What is the weather in Taipei?", "Any news today?", "How do I get to the train station?"])
def test_qa_web_functions_say_offline(server, browser, question):
    from selenium.webdriver.common.by import By

    if browser.execute_script("return document.body.dataset.mode") != "qa":
        open_page(browser, server)
        browser.find_element(By.ID, "mode-qa").click()
    n = len(robot_messages(browser))
    browser.find_element(By.CSS_SELECTOR, f'.chip[data-text="{question}"]').click()
    wait(browser, lambda d: len(robot_messages(d)) > n)
    li = robot_messages(browser)[n]
    assert "offline" in li.get_attribute("class") and re.match(r"I can't reach the (weather|news|map) service right now\.", li.text)


def test_injection_is_shown_as_text(server, browser):
    from selenium.webdriver.common.by import By

    open_page(browser, server)
    evil = '<img src=x onerror="document.body.dataset.pwned=1"><script>document.body.dataset.pwned=2</script>'
    send(browser, evil)
    mine = browser.find_elements(By.CSS_SELECTOR, "#log li.you")[-1]
    assert mine.text == evil and not mine.find_elements(By.TAG_NAME, "img")
    assert browser.execute_script("return document.body.dataset.pwned") is None
    assert not browser.find_elements(By.CSS_SELECTOR, "#log script, #log img[src='x']")


def test_empty_and_long_input_and_speech_notice(server, browser):
    from selenium.webdriver.common.by import By

    open_page(browser, server)
    browser.find_element(By.ID, "send").click()
    assert browser.find_element(By.ID, "notice").text == "Type something first."
    assert browser.find_element(By.ID, "mic").is_enabled()  # speech to text is on
    browser.refresh()
    wait(browser, lambda d: d.execute_script("return document.body.dataset.ready === '1'"))
    assert "Speech input is off" not in browser.find_element(By.ID, "notice").text
    # the text box caps what a person types at the server's limit
    assert browser.find_element(By.ID, "text").get_attribute("maxlength") == "1000"


def _fake_microphone_file(path: Path, text: str, voice: str, speed: int) -> Path:
    """A 16 kHz WAV of ``text`` spoken by eSpeak NG with 0.8 s of quiet before and 2 s after (the page stops
    recording after 1 s of quiet; Chromium loops the file)."""
    import numpy as np

    from irobotics.apps.speech import synthesize
    from irobotics.apps.stt import read_wav, wav16

    pcm = read_wav(synthesize(text, voice=voice, speed=speed))
    rng = np.random.default_rng(0)
    quiet = lambda s: rng.integers(-20, 21, int(16000 * s)).astype(np.int16)  # noqa: E731 - a quiet room, not digital zero
    path.write_bytes(wav16(np.concatenate([quiet(0.8), pcm, quiet(2.0)])))
    return path


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng to speak the request")
def test_speech_in_through_the_microphone(server, tmp_path):
    from selenium.webdriver.common.by import By

    wav = _fake_microphone_file(tmp_path / "request.wav", "play some music", "en-us+f3", 175)
    drv = make_browser("--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream",
                       f"--use-file-for-fake-audio-capture={wav}")
    try:
        open_page(drv, server)
        drv.find_element(By.ID, "mode-qa").click()
        mic = drv.find_element(By.ID, "mic")
        assert mic.is_enabled()
        n = len(robot_messages(drv))
        mic.click()
        wait(drv, lambda d: "listening" in d.find_element(By.ID, "mic").get_attribute("class"), 5)
        # the page stops by itself after the request (1 s of quiet), sends it and shows what it heard
        wait(drv, lambda d: len(robot_messages(d)) > n or d.find_elements(By.CSS_SELECTOR, "#log li.error"), 30)
        assert not drv.find_elements(By.CSS_SELECTOR, "#log li.error"), drv.find_element(By.ID, "log").text
        heard = drv.find_elements(By.CSS_SELECTOR, "#log li.you.heard")[-1].text.splitlines()[0]
        li = robot_messages(drv)[n]
        assert "music" in heard and li.get_attribute("data-category") == "music", (heard, li.text)
        assert li.find_element(By.TAG_NAME, "audio").get_attribute("src").endswith(".wav")
        assert "listening" not in drv.find_element(By.ID, "mic").get_attribute("class")
    finally:
        drv.quit()


@pytest.fixture(scope="module")
def lively_server(tmp_path_factory):
    cfg = tmp_path_factory.mktemp("robot") / "robot.yaml"
    cfg.write_text("tick_seconds: 0.25\n" + dead_providers())
    url, proc = start_server("--policy", "--no-stt", "--config", str(cfg))
    yield url
    stop_server(proc)


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng to speak the question")
def test_the_robots_own_question_is_shown_and_spoken(lively_server, browser):
    from selenium.webdriver.common.by import By

    open_page(browser, lively_server)
    assert browser.find_element(By.ID, "policy").is_selected()
    send(browser, "hello robot")  # a person is present
    t0 = time.monotonic()
    # the published policy chooses by itself when to ask; every step is 0.25 s here
    wait(browser, lambda d: d.find_elements(By.CSS_SELECTOR, "#log li.robot.asks"), 90)
    li = browser.find_elements(By.CSS_SELECTOR, "#log li.robot.asks")[0]
    state = browser.execute_script("return fetch('/api/state').then(r => r.json())")
    assert state["asks"] >= 1 and li.text.splitlines()[0].strip() and li.text.splitlines()[0].endswith("?")
    assert browser.find_element(By.ID, "question").text
    wait(browser, lambda d: li.get_attribute("data-spoken") == "1", 10)  # its speech plays
    assert time.monotonic() - t0 < 90



def test_policy_toggle_lets_the_robot_act(server, browser):
    from selenium.webdriver.common.by import By

    open_page(browser, server)
    toggle = browser.find_element(By.ID, "policy")
    assert not toggle.is_selected() and toggle.is_enabled()
    toggle.click()
    li = send(browser, "good morning")
    assert li.get_attribute("data-mode") == "chitchat"
    wait(browser, lambda d: d.find_element(By.ID, "acted").text.startswith("acted: "))
    browser.refresh()
    wait(browser, lambda d: d.execute_script("return document.body.dataset.ready === '1'"))
    wait(browser, lambda d: d.find_element(By.ID, "policy").is_selected())


def test_desktop_layout(server, browser):
    open_page(browser, server)
    browser.set_window_size(1440, 900)
    try:
        assert browser.execute_script("return document.documentElement.scrollWidth <= innerWidth")
        w = browser.execute_script("return document.querySelector('.robot-panel').getBoundingClientRect().width")
        assert w == pytest.approx(340, abs=2)
    finally:
        browser.set_window_size(1024, 600)
