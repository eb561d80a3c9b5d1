"""An episode of ``irobotics/SocialRobot-v0`` as a page that can be read (Wu et al. 2019, Figs. 1-2 and 9): the
drives and the mood over time, and at each ask / chat step the scene image with the question and the user's
answer, or the utterance, the raw reply and the reply in the mood's style.

:func:`write_storyboard` takes the ``trace`` of :func:`irobotics.envs.social.rollout.social_rollout` and writes
``index.html`` with ``drives_mood.png`` and one ``scene_SEED.png`` per scene shown, into a folder.
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np

from irobotics.envs.homeostatic.config import ACTIONS, DRIVES
from irobotics.envs.social.env import scene_graph


def _plot(path: Path, trace: dict, eta: float) -> None:
    from irobotics.report import figure, save_figure

    t = np.arange(1, len(trace["mood_value"]) + 1)
    fig, (ax1, ax2) = figure(2, 1, figsize=(10, 6), sharex=True)
    for i, d in enumerate(DRIVES):
        ax1.plot(t, trace["drives"][:, i], label=d, lw=1)
    ax1.axhline(0.9, color="k", ls="--", lw=0.8, label="insecure (0.9)")
    ax1.set_ylabel("drive")
    ax1.legend(ncol=4, fontsize=7)
    ax2.plot(t, trace["mood_value"], color="tab:purple", lw=1, label="mood value v (eq. 4)")
    ax2.axhline(eta, color="k", ls="--", lw=0.8, label=f"eta = {eta}")
    act = np.asarray(trace["action"])
    for a, c in ((4, "tab:green"), (5, "tab:orange")):
        m = act == a
        ax2.scatter(t[m], np.asarray(trace["mood_value"])[m], s=6, color=c, label=ACTIONS[a], zorder=3)
    ax2.set_xlabel("step")
    ax2.set_ylabel("v")
    ax2.legend(fontsize=7)
    save_figure(fig, path)


def write_storyboard(directory: str | Path, trace: dict, *, eta: float = 0.44, title: str = "SocialRobot-v0 episode",
                     max_entries: int | None = None) -> Path:
    """Write the storyboard of one traced episode into ``directory`` (every ask / chat step, or the first
    ``max_entries``); returns the path of ``index.html``."""
    import cv2

    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    _plot(d / "drives_mood.png", trace, eta)
    rows, shown = [], set()
    for t, (a, txt) in enumerate(zip(trace["action"], trace["text"])):
        if a not in (4, 5) or not txt:
            continue
        if max_entries is not None and len(rows) >= max_entries:
            break
        seed = int(trace["scene_seed"][t])
        mood = trace["mood"][t]
        who = "a user is present" if trace["human"][t] else "nobody is present"
        head = f"step {t + 1}: <b>{ACTIONS[a]}</b> ({who}; mood after the step: {mood}, v = {trace['mood_value'][t]:.3f}; reward {trace['reward'][t]:+.3f})"
        if a == 4:
            if seed not in shown:
                from irobotics.datasets.scenes import render

                img = render(scene_graph(seed))
                cv2.imwrite(str(d / f"scene_{seed}.png"), cv2.resize(img[:, :, ::-1], (192, 192), interpolation=cv2.INTER_NEAREST))
                shown.add(seed)
            ans = txt.get("answer")
            body = (f"<img src='scene_{seed}.png' width=192 height=192 alt='scene {seed}'><br>robot: <i>{html.escape(str(txt.get('question')))}</i><br>"
                    f"user: {html.escape(ans) if ans is not None else '(irrelevant to the scene: no answer; curiosity not satisfied)'}")
        else:
            body = (f"user: <i>{html.escape(str(txt.get('utterance')))}</i><br>chit-chat: {html.escape(str(txt.get('raw_reply')))}<br>"
                    f"robot ({html.escape(str(txt.get('reply_style')))} style; the judge reads {html.escape(str(txt.get('judged_style')))}): "
                    f"<b>{html.escape(str(txt.get('reply')))}</b>")
        rows.append(f"<div class='e'><p>{head}</p><p>{body}</p></div>")
    page = ["<!doctype html><html><head><meta charset='utf-8'><title>" + html.escape(title) + "</title>",
            "<style>body{font-family:sans-serif;max-width:900px;margin:auto} .e{border-bottom:1px solid #ccc;padding:6px}</style></head><body>",
            f"<h1>{html.escape(title)}</h1>", "<img src='drives_mood.png' width=900 alt='drives and mood'>",
            f"<p>{len(rows)} ask / chat steps shown (of {int(sum(1 for a in trace['action'] if a in (4, 5)))}).</p>", *rows, "</body></html>"]
    path = d / "index.html"
    path.write_text("\n".join(page), encoding="utf-8")
    return path
