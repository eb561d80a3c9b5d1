"""The robot's own questions on its page (docs/web.md, Wu et al. 2019 Sections III-B and III-D): how often the published
policy chooses *asking question* while a person is at the pad, how soon its question reaches the page, and how
relevant the questions are.

    python benchmarks/robot_questions.py [--minutes 10] [--seeds 8] [--out benchmarks/results/robot_questions.json]

The app (``create_app`` with the published models: ``checkpoints/social_robot_ddqn``, ``checkpoints/vqg``) runs in this
process on a simulated clock. A page polls ``/api/state`` every second (as the page does); the policy acts once per
``tick_seconds`` of that clock; the person turns the policy on, then says a chit-chat line every 30 s (so they are
present). Per seed (one session each) over ``--minutes`` simulated minutes:

* questions per minute (from the polls' steps and the steps before each turn) and the time from turning the policy on
  to the first question;
* latency: a question is in the answer of the very poll whose step asked it (the step runs in that request), so it
  reaches the page at most one poll interval after its step was due; its speech is synthesized when the page fetches
  it (the real eSpeak NG time is measured here);
* relevance, by the scene's ground truth (the page's robot never sees it): a question parses to a meaning, and its
  presuppositions hold in the scene (:func:`irobotics.agents.vqg.metrics.frame_true`, the VQG's own check applied to
  the truth), and it is about something in the scene (``frame_on_topic``).

Two arms: the person's presence observed while they talk (what the app does: SHum is true within a minute of their
last turn) and the environment's simulated presence alone (arrivals 0.02, departures 0.06 per step), at the default
2 s tick and at 1 s.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from _common import write_result  # noqa: E402  (benchmarks/ is on sys.path when a script runs)

LINES = ["hello robot", "how are you today?", "what do you like to do?", "i like music", "tell me something",
         "you are a good robot", "what can you see?", "i had a nice day"]


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def run_arm(models, seed: int, minutes: float, tick: float, observe_presence: bool) -> dict:
    from fastapi.testclient import TestClient

    from irobotics.agents.vqg.metrics import frame_on_topic, frame_true
    from irobotics.apps import server as srv
    from irobotics.apps.robot import RobotConfig
    from irobotics.datasets.questions import parse

    clock = Clock()
    app = srv.create_app(RobotConfig(tick_seconds=tick), models, seed=seed, stt=False, clock=clock)
    c = TestClient(app, base_url="http://127.0.0.1")
    c.get("/api/state")
    c.post("/api/policy", json={"on": True})
    sess = next(iter(app.state.sessions.live.values()))
    robot = sess.robot
    if not observe_presence:  # the env's own Markov chain of presence: the app never tells the robot
        srv.PRESENCE_SECONDS, saved = -1.0, srv.PRESENCE_SECONDS
    seen, asks = 0, []
    try:
        for sec in range(int(minutes * 60)):
            clock.t += 1.0
            if sec % 30 == 0:
                t = c.post("/api/say", json={"text": LINES[(sec // 30) % len(LINES)], "mode": "chitchat"}).json()
                if not observe_presence:
                    robot.person_present = False
                if t.get("question"):
                    asks.append((clock.t, t["question"], robot.camera.frame.graph))
                seen = t["asks"]
            s = c.get("/api/state").json()
            if s["asks"] > seen:
                asks.append((clock.t, s["question"], robot.camera.frame.graph))
                seen = s["asks"]
    finally:
        if not observe_presence:
            srv.PRESENCE_SECONDS = saved
    qs = [q for _, q, _ in asks]
    frames = [parse(q) for q in qs]
    return {
        "seed": seed, "asks": robot.asks, "questions_shown": len(asks), "per_minute": robot.asks / minutes,
        "first_question_s": asks[0][0] if asks else None,
        "parsed": float(np.mean([f is not None for f in frames])) if qs else None,
        "true_of_scene": float(np.mean([frame_true(f, g) for f, (_, _, g) in zip(frames, asks)])) if qs else None,
        "on_topic": float(np.mean([frame_on_topic(f, g) for f, (_, _, g) in zip(frames, asks)])) if qs else None,
        "distinct": len(set(qs)), "examples": qs[:5],
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--out", default="benchmarks/results/robot_questions.json")
    a = ap.parse_args()
    import torch

    from irobotics.apps.robot import Models, RobotConfig

    torch.set_num_threads(1)
    models = Models.load(RobotConfig())
    res: dict = {"minutes": a.minutes, "seeds": a.seeds, "arms": {}}
    for tick in (2.0, 1.0):
        for observe in (True, False):
            name = f"tick_{tick:g}s_presence_{'observed' if observe else 'simulated'}"
            runs = [run_arm(models, 1000 + s, a.minutes, tick, observe) for s in range(a.seeds)]
            firsts = [r["first_question_s"] for r in runs if r["first_question_s"] is not None]
            res["arms"][name] = {
                "questions_per_minute_mean": float(np.mean([r["per_minute"] for r in runs])),
                "questions_per_minute_range": [float(min(r["per_minute"] for r in runs)), float(max(r["per_minute"] for r in runs))],
                "first_question_s_median": float(np.median(firsts)) if firsts else None,
                "first_question_s_max": float(max(firsts)) if firsts else None,
                "sessions_without_a_question": sum(r["first_question_s"] is None for r in runs),
                "true_of_scene": float(np.mean([r["true_of_scene"] for r in runs if r["true_of_scene"] is not None])),
                "on_topic": float(np.mean([r["on_topic"] for r in runs if r["on_topic"] is not None])),
                "parsed": float(np.mean([r["parsed"] for r in runs if r["parsed"] is not None])),
                "runs": runs,
            }
            arm = res["arms"][name]
            print(f"{name}: {arm['questions_per_minute_mean']:.2f} questions/min, first after "
                  f"{arm['first_question_s_median']} s (max {arm['first_question_s_max']}), true of the scene "
                  f"{arm['true_of_scene']:.2f}, on topic {arm['on_topic']:.2f}", flush=True)
    if shutil.which("espeak-ng"):
        from irobotics.apps.speech import synthesize

        qs = [q for arm in res["arms"].values() for r in arm["runs"] for q in r["examples"]][:20]
        ms = []
        for q in qs:
            t0 = time.perf_counter()
            synthesize(q)
            ms.append((time.perf_counter() - t0) * 1000)
        res["question_speech_synthesis_ms_median"] = float(np.median(ms))
        res["question_speech_synthesis_ms_max"] = float(max(ms))
    res["poll_seconds"] = 1.0
    res["machine"] = {"cpus": os.cpu_count(), "platform": platform.platform(), "load_average_1min": os.getloadavg()[0]}
    res["date"] = time.strftime("%Y-%m-%d")
    write_result(ROOT / a.out, res)


if __name__ == "__main__":
    main()
