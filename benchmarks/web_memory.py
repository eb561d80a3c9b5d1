"""Memory of the robot's web app with many sessions (docs/web.md; BENCHMARKS.md).

    python benchmarks/web_memory.py [--conversations 5000] [--out benchmarks/results/web_memory.json]

Builds the app in this process (``irobotics.apps.server.create_app`` with the published models) and talks to it through
Starlette's in-process client (no sockets). After 20 warm-up sessions and a garbage collection the resident set size
(RSS, ``/proc/self/status``) is the baseline; then ``--conversations`` new conversations each do what a person's first minute on
the page does: a state poll (the camera frame), a QA turn (cycling through the 8 functions: a photo, a tune stored in the
sound store, ...), a chit-chat turn and, every fourth session, its spoken reply fetched (eSpeak NG's WAV, kept in the
sound store). The extra RSS over the baseline is the figure (target: 5,000 sessions <= 500 MB). Then 20 of the sessions talk on (48 more turns
each) to a full history (a session keeps its last 20 turns) to measure what a full session keeps more (``tracemalloc``:
the objects still allocated after the turns; the RSS growth of so few turns is mostly the allocator's), and the worst
case of 5,000 sessions with full histories is extrapolated from it (the sound store is bounded by its own budget, 64 MB).
"""

from __future__ import annotations

import argparse
import gc
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from _common import write_result  # noqa: E402  (benchmarks/ is on sys.path when a script runs)

QA = ["what time is it?", "what is a social robot?", "what topics are related to that?", "take a photo",
      "play some music", "what is the weather in taipei?", "any news today?", "how do i get to the train station?"]
CHAT = ["hello there", "how are you today?", "i had a long day at work", "you are a good robot", "tell me a joke"]


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS in /proc/self/status")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--conversations", dest="sessions", metavar="N", type=int, default=5000)
    ap.add_argument("--out", default="benchmarks/results/web_memory.json")
    a = ap.parse_args()
    import torch
    from fastapi.testclient import TestClient

    from irobotics.apps.robot import Models, RobotConfig
    from irobotics.apps.server import create_app

    torch.set_num_threads(1)
    config = RobotConfig()
    app = create_app(config, Models.load(config), seed=0, stt=False, max_sessions=a.sessions + 20)

    c = TestClient(app, base_url="http://127.0.0.1")

    def person(k: int, turns: int = 1) -> None:
        c.cookies.clear()  # a new person: no session cookie yet
        c.get("/api/state").raise_for_status()
        for i in range(turns):
            c.post("/api/say", json={"text": QA[(k + i) % len(QA)], "mode": "qa"}).raise_for_status()
            t = c.post("/api/say", json={"text": CHAT[(k + i) % len(CHAT)], "mode": "chitchat"})
            t.raise_for_status()
            if i == 0 and k % 4 == 0 and t.json().get("speech"):
                c.get(t.json()["speech"]).raise_for_status()

    for k in range(20):
        person(k)
    gc.collect()
    base = rss_mb()
    t0 = time.perf_counter()
    for k in range(a.sessions):
        person(k)
        if (k + 1) % 1000 == 0:
            print(f"{k + 1} sessions, RSS {rss_mb():.0f} MB", flush=True)
    elapsed = time.perf_counter() - t0
    gc.collect()
    after = rss_mb()
    sessions = app.state.sessions
    # 20 sessions talk on to a full history (48 more turns; a session keeps its last 20)
    import tracemalloc

    tracemalloc.start()
    snap0 = tracemalloc.take_snapshot()
    before_long, store_before = rss_mb(), app.state.audio.bytes
    sids = list(sessions.live)[:20]
    c.cookies.clear()
    for k, sid in enumerate(sids):
        h = {"X-Session-Id": sid}
        for i in range(24):
            c.post("/api/say", json={"text": QA[(k + i) % len(QA)], "mode": "qa"}, headers=h).raise_for_status()
            c.post("/api/say", json={"text": CHAT[(k + i) % len(CHAT)], "mode": "chitchat"}, headers=h).raise_for_status()
    gc.collect()
    # what a full session costs over a fresh one, without the sound store's growth (its tunes; the store has its own budget)
    full_kb = ((rss_mb() - before_long) * 2**20 - (app.state.audio.bytes - store_before)) / 1024 / 20
    # what stays allocated (Python and numpy objects still alive: the kept turns, ...), less the sound store's bytes
    kept = sum(st.size_diff for st in tracemalloc.take_snapshot().compare_to(snap0, "filename"))
    retained_kb = (kept - (app.state.audio.bytes - store_before)) / 1024 / 20
    tracemalloc.stop()
    history = [len(sessions[s].robot.history) for s in sids]
    extra = after - base
    res = {
        "sessions": len(sessions), "baseline_rss_mb": base, "rss_mb": after, "extra_rss_mb": extra,
        "extra_kb_per_session": extra * 1024 / a.sessions, "seconds_to_create": elapsed,
        "sound_store_mb": app.state.audio.bytes / 2**20, "sound_store_budget_mb": app.state.audio.max_bytes / 2**20,
        "full_history_extra_kb_per_session": full_kb, "full_history_retained_kb_per_session": retained_kb,
        "history_lengths": sorted(set(history)),
        "extra_rss_without_sound_store_mb": extra - app.state.audio.bytes / 2**20,
        "worst_case_5000_full_histories_mb": extra * 5000 / a.sessions + 5000 * retained_kb / 1024,
        "targets": {"extra_rss_mb_5000<=500": extra * 5000 / a.sessions <= 500,
                    "worst_case_5000_full_histories_mb<=500": extra * 5000 / a.sessions + 5000 * retained_kb / 1024 <= 500},
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(), "load_average_1min": os.getloadavg()[0]},
        "date": time.strftime("%Y-%m-%d"),
    }
    write_result(ROOT / a.out, res)
    print(f"{a.sessions} sessions: {extra:.0f} MB extra RSS ({res['extra_kb_per_session']:.1f} KB each); a full history "
          f"{retained_kb:.1f} KB more kept ({full_kb:.1f} KB of RSS); 5,000 full histories ~{res['worst_case_5000_full_histories_mb']:.0f} MB")


if __name__ == "__main__":
    main()
