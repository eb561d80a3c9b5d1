"""Latency of a turn of the robot's web app, measured through its HTTP API (docs/web.md; BENCHMARKS.md).

    python benchmarks/web_latency.py [--turns 60] [--clients 8] [--out benchmarks/results/web_latency.json]
    python benchmarks/web_latency.py --stt-engine pocketsphinx --out benchmarks/results/web_latency_pocketsphinx.json

Starts ``python -m irobotics.apps.serve`` (the published models, one torch thread, speech to text built at start) on a
free loopback port, then measures on the client, wall time per request:

1. one session, one request after the other, after 5 warm-up turns of each kind: ``--turns`` chit-chat turns
   (``POST /api/say`` ``mode=chitchat``: the reply, the person's sentiment, the style transfer into the mood),
   ``--turns`` QA turns cycling through the 8 QA functions (a photo includes its PNG, a tune its WAV), and
   ``--turns // 3`` spoken turns (``POST /api/listen?mode=qa``: a 3.0 s WAV of a QA request spoken by eSpeak NG,
   transcribed, then answered); the peer is ``GET /api/info`` (the HTTP floor: no model runs);
2. ``--clients`` sessions at once, each in its own thread doing what the page does: a state poll, a chit-chat turn,
   a state poll, a QA turn, ... (``--turns`` requests each), once with text turns only and once with every fourth
   turn spoken.

Targets on 2 cores: QA turn <= 100 ms median, chit-chat turn <= 200 ms p95, a spoken turn of a 3 s utterance <= 1.5 s
(median), the 8 concurrent clients with a p95 <= 1 s.
"""

from __future__ import annotations

import argparse
import os
import platform
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx
import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when a script runs

ROOT = Path(__file__).resolve().parent.parent
CHITCHAT = ["hello there", "how are you today?", "what do you like to do?", "i had a long day at work",
            "tell me a joke", "do you like music?", "the weather is lovely", "i am a bit sad", "you are a good robot",
            "what is your favourite food?", "where do you live?", "good night"]
QA = ["what time is it?", "what is a social robot?", "what topics are related to that?", "take a photo",
      "play some music", "what is the weather in taipei?", "any news today?", "how do i get to the train station?"]
SPOKEN = ["what is the weather going to be like in taipei tomorrow", "can you tell me what time it is in london right now",
          "show me the way to the nearest train station please", "i would like to hear some happy music now"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def timed(fn, n: int) -> list[float]:
    out = []
    for i in range(n):
        t = time.perf_counter()
        fn(i)
        out.append((time.perf_counter() - t) * 1000)
    return out


def stats(ms: list[float]) -> dict[str, float]:
    a = np.asarray(ms)
    return {"n": len(ms), "median_ms": float(np.median(a)), "p95_ms": float(np.percentile(a, 95)), "max_ms": float(a.max()),
            "mean_ms": float(a.mean())}


def utterances(seconds: float = 3.0) -> list[bytes]:
    """WAVs of :data:`SPOKEN` by eSpeak NG (en-us, 150 wpm), each cut or padded with quiet to ``seconds``."""
    sys.path.insert(0, str(ROOT))
    from irobotics.apps.speech import synthesize
    from irobotics.apps.stt import read_wav, wav16

    out = []
    n = int(16000 * seconds)
    for text in SPOKEN:
        pcm = read_wav(synthesize(text, voice="en-us", speed=150))[:n]
        out.append(wav16(np.concatenate([pcm, np.zeros(n - len(pcm), np.int16)])))
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--turns", type=int, default=60)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--stt-engine", choices=["whisper", "pocketsphinx"], default=None, help="the server's (default: Whisper where installed)")
    ap.add_argument("--out", default="benchmarks/results/web_latency.json")
    a = ap.parse_args()
    wavs = utterances()
    port = free_port()
    env = dict(os.environ, PYTHONWARNINGS="ignore", OMP_NUM_THREADS="1")
    engine = ["--stt-engine", a.stt_engine] if a.stt_engine else []
    proc = subprocess.Popen([sys.executable, "-m", "irobotics.apps.serve", "--port", str(port), "--seed", "0",
                             "--log-level", "warning", *engine], cwd=ROOT, env=env)
    url = f"http://127.0.0.1:{port}"
    try:
        with httpx.Client(base_url=url, timeout=60) as c:
            for _ in range(1200):
                try:
                    info = c.get("/api/info").json()
                    break
                except httpx.TransportError:
                    time.sleep(0.1)
            else:
                raise RuntimeError("the server did not start")

            def say(text: str, mode: str, client=c) -> dict:
                r = client.post("/api/say", json={"text": text, "mode": mode})
                r.raise_for_status()
                return r.json()

            def listen(wav: bytes, client=c) -> dict:
                r = client.post("/api/listen?mode=qa", content=wav, headers={"content-type": "audio/wav"})
                r.raise_for_status()
                return r.json()

            for i in range(5):
                say(CHITCHAT[i], "chitchat")
                say(QA[i], "qa")
            listen(wavs[0])
            floor = timed(lambda i: c.get("/api/info").raise_for_status(), a.turns)
            chit = timed(lambda i: say(CHITCHAT[i % len(CHITCHAT)], "chitchat"), a.turns)
            qa = timed(lambda i: say(QA[i % len(QA)], "qa"), a.turns)
            heard: list[dict] = []
            spoken = timed(lambda i: heard.append(listen(wavs[i % len(wavs)])), max(4, a.turns // 3))
            per_function = {}
            for k, q in enumerate(QA):
                per_function[say(q, "qa")["category"]] = stats(qa[k::len(QA)])

            def crowd(with_speech: bool) -> dict:
                times: list[float] = []
                kinds: dict[str, list[float]] = {"state": [], "chitchat": [], "qa": [], "spoken": []}
                errors: list[str] = []
                lock = threading.Lock()

                def person(k: int) -> None:
                    with httpx.Client(base_url=url, timeout=60) as pc:
                        for i in range(a.turns):
                            t = time.perf_counter()
                            kind = ("state" if i % 2 == 0 else "spoken" if with_speech and i % 8 == 7 else
                                    "chitchat" if i % 4 == 1 else "qa")
                            try:
                                if kind == "state":
                                    pc.get("/api/state").raise_for_status()
                                elif kind == "spoken":
                                    listen(wavs[(k + i) % len(wavs)], pc)
                                elif kind == "chitchat":
                                    say(CHITCHAT[(k + i) % len(CHITCHAT)], "chitchat", pc)
                                else:
                                    say(QA[(k + i) % len(QA)], "qa", pc)
                            except httpx.HTTPError as exc:
                                with lock:
                                    errors.append(str(exc))
                            with lock:
                                times.append((time.perf_counter() - t) * 1000)
                                kinds[kind].append(times[-1])

                threads = [threading.Thread(target=person, args=(k,)) for k in range(a.clients)]
                t0 = time.perf_counter()
                for th in threads:
                    th.start()
                for th in threads:
                    th.join()
                return {**stats(times), "errors": len(errors), "wall_s": time.perf_counter() - t0,
                        "per_kind": {k: stats(v) for k, v in kinds.items() if v},
                        "text_requests": stats([x for k, v in kinds.items() if k != "spoken" for x in v])}

            crowd_text = crowd(False)
            crowd_speech = crowd(True)
    finally:
        proc.terminate()
        proc.wait(10)
    res = {
        "chitchat_turn": stats(chit), "qa_turn": stats(qa), "qa_turn_per_function": per_function,
        "spoken_turn_3s": {**stats(spoken), "stt_seconds_median": float(np.median([h["stt_seconds"] for h in heard])),
                           "heard": sorted({h["heard"] for h in heard}), "spoken": SPOKEN},
        "http_floor_get_info": stats(floor),
        f"{a.clients}_clients_text": crowd_text, f"{a.clients}_clients_with_speech": crowd_speech,
        "chitchat_model": info["chitchat_model"], "style_transfer": info["style_transfer"], "stt": info["stt"], "stt_engine": info.get("stt_engine"),
        "targets": {"qa_median_ms<=100": stats(qa)["median_ms"] <= 100, "chitchat_p95_ms<=200": stats(chit)["p95_ms"] <= 200,
                    "spoken_3s_median_ms<=1500": stats(spoken)["median_ms"] <= 1500,
                    f"{a.clients}_clients_text_p95_ms<=1000": crowd_text["p95_ms"] <= 1000,
                    f"{a.clients}_clients_with_speech_p95_ms<=1000": crowd_speech["p95_ms"] <= 1000},
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version(),
                    "load_average_1min": os.getloadavg()[0]},
        "date": time.strftime("%Y-%m-%d"),
    }
    write_result(a.out, res)
    for k in ("chitchat_turn", "qa_turn", "spoken_turn_3s", "http_floor_get_info", f"{a.clients}_clients_text",
              f"{a.clients}_clients_with_speech"):
        print(f"{k}: median {res[k]['median_ms']:.1f} ms, p95 {res[k]['p95_ms']:.1f} ms")
    print(f"chit-chat model: {res['chitchat_model']}; targets: {res['targets']}")


if __name__ == "__main__":
    main()
