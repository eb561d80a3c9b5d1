"""The style_dev round `person_guard` (README.md): the robot's talk on the dev prompts with the style editor told the
person's emotion (after a negative turn only the edits allowed for a negative reply) and without it, same prompts,
moods and seeds as ``python eval.py experiment=chitchat data.eval_split=dev``; the turns whose heard reply differs
are written as records (``policy`` person_guard / no_person_guard) and as items for a blind batch.

    python data/chat_eval/style_dev/person_guard.py --out /tmp/person_guard
    python -m irobotics.dialogue.ratings batches /tmp/person_guard/items.jsonl /tmp/person_guard/batches --batches 1 --seed 11
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

ROOT = Path(__file__).resolve().parents[3]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    logging.basicConfig(level=logging.INFO)
    from irobotics.dialogue.chat import ChatSession
    from irobotics.dialogue.persona import body_phrases
    from irobotics.dialogue.ratings import item_key, read_jsonl
    from irobotics.dialogue.system import Talk
    from irobotics.envs.social.speech import intended_style

    seed = int(OmegaConf.load(ROOT / "configs" / "experiment" / "chitchat.yaml").eval.seed)
    d = ROOT / "data" / "chat_eval"
    prompts = [{"id": s["id"], "turns": [s["text"]]} for s in read_jsonl(d / "dev_single.jsonl")]
    prompts += [{"id": c["id"], "turns": list(c["turns"])} for c in read_jsonl(d / "dev_conversations.jsonl")]
    moods = np.random.default_rng([seed, 4]).uniform(0.0, 1.0, len(prompts))  # irobotics.tasks.chitchat._styles
    talk = Talk.load()
    guarded = talk.editor

    def heard(policy: str) -> list[dict]:
        talk.editor = guarded if policy == "person_guard" else (lambda reply, style, rng, person=0: guarded(reply, style, rng))
        out = []
        for n, p in enumerate(prompts):
            session, hist = ChatSession(seed=seed + n), []
            for k, text in enumerate(p["turns"]):
                emotion = talk.emotion(text)
                style = intended_style(float(moods[n]), emotion)
                t = talk.turn(session, text, style, body_phrases(intended_style(float(moods[n]), cheer_up=False)))
                ctx = [*hist, text]
                out.append({"policy": policy, "id": p["id"], "turn": k, "style": style, "emotion": emotion, "context": ctx,
                            "raw": t.raw.text, "reply": t.text, "key": item_key(ctx, t.text)})
                hist += [text, t.text]
        return out

    new, old = heard("person_guard"), heard("no_person_guard")
    changed = [(x, y) for x, y in zip(new, old) if x["key"] != y["key"]]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "records.jsonl", "w") as f:
        for pair in changed:
            for r in pair:
                f.write(json.dumps(r) + "\n")
    items = {r["key"]: {"key": r["key"], "context": r["context"], "reply": r["reply"]} for pair in changed for r in pair}
    with open(out / "items.jsonl", "w") as f:
        for it in items.values():
            f.write(json.dumps(it) + "\n")
    logging.info("%d of %d dev turns differ; %d items", len(changed), len(new), len(items))


if __name__ == "__main__":
    main()
