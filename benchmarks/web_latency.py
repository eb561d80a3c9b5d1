"""Latency of a turn of the robot's web app, measured through its HTTP API.

    python benchmarks/web_latency.py [--turns 60] [--out benchmarks/results/web_latency.json]

Starts ``python -m irobotics.apps.serve`` (the published models, one torch thread) on a free loopback port, then
one client session sends, one after the other, ``--turns`` chit-chat turns (``POST /api/say`` with
``mode=chitchat``: the chit-chat reply, the person's sentiment and the style transfer into the mood) and
``--turns`` QA turns cycling through the 8 QA functions (``mode=qa``: category, keywords, the function's answer;
a photo includes its PNG, a tune its WAV synthesis). Wall time per request on the client, after 5 warm-up
turns of each. The peer measured in the same run is ``GET /api/info`` (the HTTP floor: no model runs).
Targets: chit-chat turn <= 200 ms and QA turn <= 100 ms on 2 cores, judged on the 95th percentile.
"""

from __future__ import annotations

import argparse
import os
import platform
import socket
import subprocess
import sys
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


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--turns", type=int, default=60)
    ap.add_argument("--out", default="benchmarks/results/web_latency.json")
    a = ap.parse_args()
    port = free_port()
    env = dict(os.environ, PYTHONWARNINGS="ignore", OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "irobotics.apps.serve", "--port", str(port), "--seed", "0",
                             "--log-level", "warning"], cwd=ROOT, env=env)
    url = f"http://127.0.0.1:{port}"
    try:
        with httpx.Client(base_url=url, timeout=30) as c:
            for _ in range(600):
                try:
                    info = c.get("/api/info").json()
                    break
                except httpx.TransportError:
                    time.sleep(0.1)
            else:
                raise RuntimeError("the server did not start")

            def say(text: str, mode: str) -> dict:
                r = c.post("/api/say", json={"text": text, "mode": mode})
                r.raise_for_status()
                return r.json()

            for i in range(5):
                say(CHITCHAT[i], "chitchat")
                say(QA[i], "qa")
            floor = timed(lambda i: c.get("/api/info").raise_for_status(), a.turns)
            chit = timed(lambda i: say(CHITCHAT[i % len(CHITCHAT)], "chitchat"), a.turns)
            qa = timed(lambda i: say(QA[i % len(QA)], "qa"), a.turns)
            per_function = {}
            for k, q in enumerate(QA):
                per_function[say(q, "qa")["category"]] = stats(qa[k::len(QA)])
    finally:
        proc.terminate()
        proc.wait(10)
    res = {
        "chitchat_turn": stats(chit), "qa_turn": stats(qa), "qa_turn_per_function": per_function,
        "http_floor_get_info": stats(floor),
        "chitchat_model": info["chitchat_model"], "style_transfer": info["style_transfer"],
        "targets": {"chitchat_p95_ms<=200": stats(chit)["p95_ms"] <= 200, "qa_p95_ms<=100": stats(qa)["p95_ms"] <= 100},
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version(),
                    "load_average_1min": os.getloadavg()[0]},
        "date": time.strftime("%Y-%m-%d"),
    }
    write_result(a.out, res)
    for k in ("chitchat_turn", "qa_turn", "http_floor_get_info"):
        print(f"{k}: median {res[k]['median_ms']:.1f} ms, p95 {res[k]['p95_ms']:.1f} ms")
    print(f"chit-chat model: {res['chitchat_model']}; targets: {res['targets']}")


if __name__ == "__main__":
    main()
