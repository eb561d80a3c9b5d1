"""Chit-chat task (Wu et al. 2019, Section III-C): train the paper's seq2seq with attention on the Chit-Chat
Challenge conversations, and evaluate what the person hears against it and the retrieval baseline.

``train`` fits the seq2seq model (:mod:`irobotics.agents.chitchat.train`) on the (last turn, reply) pairs of the
training conversations, model selection by dev BLEU, and evaluates. ``evaluate`` answers the held-out prompts
written for this evaluation (``data/chat_eval/{split}_single.jsonl`` and ``{split}_conversations.jsonl``; the
split is ``data.eval_split``) with four systems:

* ``seq2seq``: the paper's model (the evaluated checkpoint; it reads the last turn only);
* ``retrieval``: the reply of the nearest training turn by TF-IDF (:mod:`irobotics.agents.chitchat.retrieval`);
* ``served_raw``: the robot's chit-chat before the style (:mod:`irobotics.dialogue.chat`: memory, persona, the
  trained ranker over the reply pool), in the conversation as the person heard it;
* ``served``: the same reply in the style of the robot's mood (:mod:`irobotics.dialogue.style`), what the person
  hears. Each prompt (conversation) draws the robot's mood value from ``eval.seed``; the style follows eq. 4 and
  the paper's cheer-up rule (:func:`irobotics.envs.social.speech.intended_style`).

Figures per system: blind ratings (sensible, specific, SSA; :mod:`irobotics.dialogue.ratings`, read from
``data.ratings``; the items without a rating are written to ``to_rate.jsonl`` in the run folder), response
selection hits@1 among 20 on held-out conversation pairs (each system's own scorer), distinct-1/2, and the share
the independent on-topic check accepts (:mod:`irobotics.agents.chitchat.topic_judge`, calibrated on dev pairs).
The style is judged by the raters (the mood they hear), the published Yelp style judge and VADER; the memory by the held-out recall checks
(``{split}_memory.jsonl``... ``memory_{split}.jsonl``). Targets: ``eval.targets`` of ``configs/experiment/chitchat.yaml``.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np

from irobotics.agents.chitchat.config import ChitChatConfig
from irobotics.agents.chitchat.metrics import distinct_n
from irobotics.agents.loading import load_checkpoint
from irobotics.checkpoint import repo_path
from irobotics.config import RunConfig
from irobotics.datasets.chitchat_corpus import ChitChatCorpusConfig, pairs
from irobotics.datasets.dialogue import Pair
from irobotics.dialogue.ratings import agreement, item_key, load_ratings, read_jsonl, ssa
from irobotics.errors import ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import markdown_table, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)
SYSTEMS = ("seq2seq", "retrieval", "served_raw", "served")


def _check(cfg: RunConfig) -> None:
    if not isinstance(cfg.agent, ChitChatConfig):
        raise ConfigError(f"agent: the chitchat task needs agent=chitchat, got {type(cfg.agent).__name__}")
    if not isinstance(cfg.data, ChitChatCorpusConfig):
        raise ConfigError(f"data: the chitchat task needs dataset=chitchat_corpus, got {type(cfg.data).__name__}")


def corpus_pairs(cfg: RunConfig, split: str) -> list[Pair]:
    """The (last turn, reply) pairs of a split, as the seq2seq model reads them."""
    return [Pair(e.context[-1], e.reply, "chitchat") for e in pairs(split, 1, cfg.data.max_words)]


def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.chitchat.train import ChitChatTrainer
    from irobotics.agents.common.device import resolve_device

    _check(cfg)
    device = resolve_device(cfg.device)
    train_pairs, dev_pairs = corpus_pairs(cfg, "train"), corpus_pairs(cfg, "dev")[:cfg.data.dev_pairs]
    trainer = ChitChatTrainer(train_pairs, dev_pairs, cfg.agent, cfg.seed, min_count=cfg.data.min_count,
                              max_tokens=cfg.data.max_tokens, device=device)
    if cfg.resume:
        trainer.load_state_dict(run.resume_state())
        log.info("resumed from %s at step %d", run.state_dir, trainer.step)

    def save(tr: ChitChatTrainer) -> None:
        tr.best_bot().save(run.checkpoint_dir, cfg.experiment, tr.best_step,
                           metrics={"dev_bleu": tr.best_bleu}, extra_meta={"training": {"history": tr.history, "seconds": tr.seconds}})
        run.save_train_state(tr.state_dict())

    log.info("training on %d pairs (vocabulary %d), %d dev pairs", len(train_pairs), len(trainer.vocab), len(dev_pairs))
    trainer.run(scalar=run.scalar, save=save, progress=cfg.progress)
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


# -- the systems on the prompts ------------------------------------------------------------------
def load_prompts(cfg: RunConfig) -> list[dict]:
    """``[{"id", "turns"}]``: the single prompts (one turn) then the conversations of ``data.eval_split``."""
    d, split = repo_path(cfg.data.eval_dir), cfg.data.eval_split
    single = read_jsonl(d / f"{split}_single.jsonl")
    convs = read_jsonl(d / f"{split}_conversations.jsonl")
    if not single and not convs:
        raise ConfigError(f"data.eval_split: no prompts in {d}/{split}_single.jsonl or {split}_conversations.jsonl")
    out = [{"id": s["id"], "turns": [s["text"]]} for s in single] + [{"id": c["id"], "turns": list(c["turns"])} for c in convs]
    return out[:cfg.data.max_prompts] if cfg.data.max_prompts else out


def _styles(cfg: RunConfig, n: int) -> np.ndarray:
    """The robot's mood value (eq. 4's v, uniform in [0, 1]) of each prompt, drawn from ``eval.seed``."""
    return np.random.default_rng([cfg.eval.base_seed(), 4]).uniform(0.0, 1.0, n)


def run_systems(cfg: RunConfig, seq2seq, talk, retrieval, prompts: list[dict]) -> list[dict]:
    """One record per (system, prompt, turn): context (the conversation so far, the person's turn last), reply."""
    from irobotics.dialogue.chat import ChatSession
    from irobotics.dialogue.persona import body_phrases
    from irobotics.dialogue.text import pretty
    from irobotics.envs.social.speech import intended_style

    out: list[dict] = []
    moods = _styles(cfg, len(prompts))
    for n, p in enumerate(prompts):
        hist = {s: [] for s in ("seq2seq", "retrieval", "served")}
        session = ChatSession(seed=cfg.eval.base_seed() + n)
        for k, text in enumerate(p["turns"]):
            rec = {"id": p["id"], "turn": k}
            s2s = pretty(seq2seq.reply([text])[0])
            ret = retrieval.replies[int(retrieval.nearest([text])[0][0])]
            emotion = talk.emotion(text)
            style = intended_style(float(moods[n]), emotion)
            t = talk.turn(session, text, style, body_phrases(intended_style(float(moods[n]), cheer_up=False)))
            for system, context, reply, extra in (
                    ("seq2seq", hist["seq2seq"], s2s, {}),
                    ("retrieval", hist["retrieval"], ret, {}),
                    ("served_raw", hist["served"], t.raw.text, {"source": t.raw.source, "intent": t.raw.intent}),
                    ("served", hist["served"], t.text, {"source": t.raw.source, "style": style, "style_reason": t.styled.reason if t.styled else None,
                                                        "emotion": emotion, "mood_value": float(moods[n])})):
                ctx = [*context, text]
                out.append({**rec, "system": system, "context": ctx, "reply": reply, "key": item_key(ctx, reply), **extra})
            hist["seq2seq"] += [text, s2s]
            hist["retrieval"] += [text, ret]
            hist["served"] += [text, t.text]
    return out


def memory_checks(cfg: RunConfig, talk) -> dict:
    """Share of the held-out recall checks (``memory_{split}.jsonl``) whose reply holds the expected fact."""
    from irobotics.dialogue.chat import ChatSession

    items = read_jsonl(repo_path(cfg.data.eval_dir) / f"memory_{cfg.data.eval_split}.jsonl")
    items = items[:cfg.data.max_prompts] if cfg.data.max_prompts else items
    ok, failures, by_slot = 0, [], {}
    for n, it in enumerate(items):
        s = ChatSession(seed=n)
        reply = ""
        for t in it["turns"]:
            reply = talk.chitchat.reply(s, t).text
        hit = it["expected"].lower() in reply.lower()
        ok += hit
        by_slot.setdefault(it["slot"], []).append(hit)
        if not hit:
            failures.append({"id": it["id"], "turns": it["turns"], "reply": reply, "expected": it["expected"]})
    return {"recalled": ok / max(len(items), 1), "checks": len(items), "by_slot": {k: float(np.mean(v)) for k, v in by_slot.items()},
            "failures": failures}


# -- automatic figures -----------------------------------------------------------------------------
def selection_hits(cfg: RunConfig, seq2seq, ranker, n: int, seed: int) -> dict:
    """hits@1 among ``candidates`` on ``n`` test pairs: the ranker (served), MiniLM cosine, TF-IDF and the seq2seq
    model's likelihood of each candidate."""
    from irobotics.agents.chitchat.ranker import DualEncoder, draw_negatives, embed_examples, hits_at_1
    from irobotics.tasks.chitchat_ranker import tfidf_hits

    ex = pairs("test", 2, cfg.data.max_words)
    emb = embed_examples(ex, ranker.encoder, cfg.data.cache_dir)
    k = ranker.cfg.candidates
    neg = draw_negatives(emb.conversation, k, seed)
    sub = np.random.default_rng([seed, 5]).permutation(len(ex))[:n]
    out = {"ranker": hits_at_1(ranker.model, emb.last[sub], emb.prev[sub], emb.reply, neg[sub], rows=sub),
           "minilm_cosine": hits_at_1(DualEncoder().eval(), emb.last[sub], emb.prev[sub], emb.reply, neg[sub], rows=sub),
           "tfidf": tfidf_hits([ex[i].context[-1] for i in sub], emb.reply_text, neg[sub], rows=sub)}
    prompts = [ex[i].context[-1] for i in sub for _ in range(k)]
    cands = [emb.reply_text[j] for i in sub for j in [i, *neg[i]]]
    ll = seq2seq.log_likelihood(prompts, cands).numpy().reshape(len(sub), k)
    out["seq2seq"] = float((ll[:, :1] > ll[:, 1:]).all(1).mean())
    out["chance"] = 1.0 / k
    return out


def topic_acceptance(cfg: RunConfig, records: list[dict], seed: int) -> dict:
    """The on-topic check: calibrated on dev pairs (true vs shuffled), then the share of each system's replies it
    accepts, and of held-out human replies (true and shuffled) as its calibration check."""
    from irobotics.agents.chitchat.topic_judge import TopicJudge, calibrate

    judge = TopicJudge()
    n = cfg.data.topic_pairs
    rng = np.random.default_rng([seed, 6])

    def true_and_shuffled(split: str) -> tuple[np.ndarray, np.ndarray]:
        ex = pairs(split, 2, cfg.data.max_words)
        idx = rng.permutation(len(ex))[:n]
        ctx = [list(ex[i].context) for i in idx]
        rep = [ex[i].reply for i in idx]
        other = [rep[(j + 1) % len(rep)] for j in range(len(rep))]
        return judge.pmi(ctx, rep), judge.pmi(ctx, other)

    dev_true, dev_shuf = true_and_shuffled("dev")
    thr = calibrate(dev_true, dev_shuf)
    test_true, test_shuf = true_and_shuffled("test")
    out = {"threshold": thr, "human_true_accepted": float(np.mean(test_true >= thr)), "human_shuffled_accepted": float(np.mean(test_shuf >= thr)),
           "dev_true_accepted": float(np.mean(dev_true >= thr)), "dev_shuffled_accepted": float(np.mean(dev_shuf >= thr))}
    pmi = judge.pmi([r["context"][-3:] for r in records], [r["reply"] for r in records])
    for r, v in zip(records, pmi):
        r["pmi"] = float(v)
    for s in SYSTEMS:
        vals = [r["pmi"] for r in records if r["system"] == s]
        out[s] = float(np.mean(np.array(vals) >= thr)) if vals else float("nan")
    return out


def style_figures(records: list[dict], ratings) -> dict:
    """The style of what the person hears: read as intended by the blind raters (their majority mood), by the Yelp
    style judge and by VADER, self-BLEU to the raw reply, how often an edit was made, and sense flips (raw sensible,
    styled not)."""
    from irobotics.agents.chitchat.emotion import vader_scores
    from irobotics.agents.common.bleu import corpus_bleu
    from irobotics.datasets.yelp import STYLES

    served = [r for r in records if r["system"] == "served" and r.get("style")]
    raw = {(r["id"], r["turn"]): r for r in records if r["system"] == "served_raw"}
    judge = load_checkpoint(repo_path("checkpoints/style_evaluators/judge"))
    texts = [r["reply"] for r in served]
    p_pos = np.asarray(judge.proba(texts)) if texts else np.zeros(0)
    want_pos = np.array([r["style"] == "positive" for r in served])
    compound = vader_scores(texts)[:, 3] if texts else np.zeros(0)
    vader_ok = np.where(want_pos, compound >= 0.05, compound <= -0.05)
    raws = [raw[(r["id"], r["turn"])]["reply"] for r in served]
    reasons = [r["style_reason"] for r in served]
    flips, both = 0, 0
    for r in served:
        a, b = ratings.get(raw[(r["id"], r["turn"])]["key"]), ratings.get(r["key"])
        if a and b:
            both += 1
            flips += int(np.mean([x["sensible"] for x in a]) >= 0.5 and np.mean([x["sensible"] for x in b]) < 0.5)
    from irobotics.dialogue.ratings import mood_read

    return {"turns": len(served), "raters_read_intended": mood_read([r["key"] for r in served], ratings, [r["style"] for r in served]),
            "judge_reads_intended": float(np.mean((p_pos >= 0.5) == want_pos)) if texts else float("nan"),
            "vader_reads_intended": float(np.mean(vader_ok)) if texts else float("nan"),
            "self_bleu": corpus_bleu(texts, [[x] for x in raws]) if texts else float("nan"),
            "edited": reasons.count("edited") / max(len(served), 1), "already": reasons.count("already") / max(len(served), 1),
            "unchanged_no_edit": reasons.count("no_edit") / max(len(served), 1),
            "positive_share": float(want_pos.mean()) if texts else float("nan"), "styles": list(STYLES),
            "sense_flips": flips, "sense_pairs_rated": both}


# -- evaluate --------------------------------------------------------------------------------------
def evaluate(cfg: RunConfig, run: Run, checkpoint: Path | str | None = None) -> dict:
    from irobotics.agents.chitchat.retrieval import RetrievalBot
    from irobotics.agents.common.device import resolve_device
    from irobotics.dialogue.system import Talk

    _check(cfg)
    device = resolve_device(cfg.device)
    path = checkpoint_path(cfg, checkpoint)
    seq2seq = load_checkpoint(path).to(device)
    talk = Talk.load(ranker=cfg.eval.baseline_checkpoints.get("chitchat_ranker", "checkpoints/chitchat_ranker"),
                     emotion=cfg.eval.baseline_checkpoints.get("person_emotion", "checkpoints/person_emotion"), device=device)
    train_pairs = corpus_pairs(cfg, "train")
    retrieval = RetrievalBot([p.prompt for p in train_pairs], [p.reply for p in train_pairs], cfg.data.max_tokens)
    prompts = load_prompts(cfg)
    log.info("answering %d prompts (%d turns) with %d systems", len(prompts), sum(len(p["turns"]) for p in prompts), len(SYSTEMS))
    records = run_systems(cfg, seq2seq, talk, retrieval, prompts)
    seed = cfg.eval.base_seed()
    ratings = load_ratings(repo_path(cfg.data.ratings))
    rated = {s: ssa([r["key"] for r in records if r["system"] == s], ratings) for s in SYSTEMS}
    single_ids = {p["id"] for p in prompts if len(p["turns"]) == 1}
    rated_single = {s: ssa([r["key"] for r in records if r["system"] == s and r["id"] in single_ids], ratings) for s in SYSTEMS}
    rated_conv = {s: ssa([r["key"] for r in records if r["system"] == s and r["id"] not in single_ids], ratings) for s in SYSTEMS}
    hits = selection_hits(cfg, seq2seq, talk.chitchat.ranker, cfg.data.selection_pairs, seed)
    hits_by_system = {"seq2seq": hits["seq2seq"], "retrieval": hits["tfidf"], "served_raw": hits["ranker"], "served": hits["ranker"]}
    topic = topic_acceptance(cfg, records, seed) if cfg.data.topic_pairs > 0 else {}
    distinct = {s: {"distinct_1": distinct_n([r["reply"] for r in records if r["system"] == s], 1),
                    "distinct_2": distinct_n([r["reply"] for r in records if r["system"] == s], 2)} for s in SYSTEMS}
    style = style_figures(records, ratings)
    if rated["served_raw"]["rated"] > 0 and rated["served"]["rated"] > 0:
        style["heard_sensible_over_raw"] = rated["served"]["sensible"] / max(rated["served_raw"]["sensible"], 1e-9)
    memory = memory_checks(cfg, talk)
    sources = {}
    for r in records:
        if r["system"] == "served":
            sources[r["source"]] = sources.get(r["source"], 0) + 1
    to_rate = [{"key": r["key"], "context": r["context"], "reply": r["reply"]} for r in records if r["key"] not in ratings]
    with open(run.dir / "replies.jsonl", "w", encoding="utf-8") as f:
        for r in records:
            f.write(json.dumps(r, ensure_ascii=False) + "\n")
    with open(run.dir / "to_rate.jsonl", "w", encoding="utf-8") as f:
        seen = set()
        for r in to_rate:
            if r["key"] not in seen:
                seen.add(r["key"])
                f.write(json.dumps(r, ensure_ascii=False) + "\n")
    metrics = {"experiment": cfg.experiment, "split": cfg.data.eval_split, "prompts": len(prompts), "single": len(single_ids),
               "conversations": len(prompts) - len(single_ids), "turns_per_system": sum(len(p["turns"]) for p in prompts),
               "rated": rated, "rated_single": rated_single, "rated_conversations": rated_conv,
               "ssa": {s: rated[s]["ssa"] for s in SYSTEMS}, "sensible": {s: rated[s]["sensible"] for s in SYSTEMS},
               "specific": {s: rated[s]["specific"] for s in SYSTEMS}, "coverage": {s: rated[s]["rated"] for s in SYSTEMS},
               "agreement": {"sensible": agreement(ratings, "sensible"), "specific": agreement(ratings, "specific")},
               "hits_at_1": hits_by_system, "selection": hits, "distinct": distinct, "on_topic": topic, "style": style,
               "memory": {k: v for k, v in memory.items() if k != "failures"}, "served_sources": sources,
               "unrated_items": len({r["key"] for r in to_rate}), "eval_seed": seed, "paper": dict(cfg.eval.paper)}
    rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(rows)
    run.write_metrics(metrics)
    _plot(run.dir / "ratings.png", metrics)
    run.write_report(_report(cfg, metrics, rows, records, memory))
    return metrics


def _plot(path: Path, m: dict) -> None:
    """Sensibleness, specificity and SSA of each system as grouped bars (the blind ratings)."""
    from irobotics.report import figure, save_figure

    fig, ax = figure(figsize=(7, 3.2))
    x = np.arange(len(SYSTEMS))
    for k, key in enumerate(("sensible", "specific", "ssa")):
        vals = [m[key][s] if np.isfinite(m[key][s]) else 0.0 for s in SYSTEMS]
        ax.bar(x + (k - 1) * 0.27, vals, 0.27, label=key)
    ax.set_xticks(x, SYSTEMS)
    ax.set_ylim(0, 1)
    ax.axhline(0.6, color="grey", lw=0.8, ls="--")
    ax.set_ylabel("share of rated replies")
    ax.set_title("blind ratings per system (dashed: SSA target 0.60)")
    ax.legend(loc="upper left", fontsize=8)
    save_figure(fig, path)


def _f(v) -> str:
    return "-" if v is None or (isinstance(v, float) and not np.isfinite(v)) else f"{v:.3f}"


def _report(cfg, m, rows, records, memory) -> str:
    names = {"seq2seq": "seq2seq with attention (the paper's model, this data)", "retrieval": "retrieval baseline (TF-IDF nearest turn)",
             "served_raw": "served, before the style", "served": "served, after the style (what the person hears)"}
    topic = m["on_topic"]
    lines = [f"# {cfg.experiment}: what the social robot says (Wu et al. 2019, Section III-C)", "",
             f"{m['single']} single prompts and {m['conversations']} conversations ({m['turns_per_system']} turns per system) of "
             f"data/chat_eval/ (split {m['split']}), written for this evaluation and kept out of training and tuning. Ratings: "
             f"{cfg.data.ratings} (blind, systems shuffled together; docs/social_robot.md says how).", "",
             markdown_table(["system", "sensible", "specific", "SSA", "rated", "hits@1 / 20", "distinct-1", "distinct-2", "on-topic accepted"],
                            [[names[s], _f(m["sensible"][s]), _f(m["specific"][s]), _f(m["ssa"][s]), _f(m["coverage"][s]),
                              _f(m["hits_at_1"][s]), _f(m["distinct"][s]["distinct_1"]), _f(m["distinct"][s]["distinct_2"]),
                              _f(topic.get(s))] for s in SYSTEMS]), "",
             "SSA on single turns / in conversations: " + "; ".join(
                 f"{s} {_f(m['rated_single'][s]['ssa'])} / {_f(m['rated_conversations'][s]['ssa'])}" for s in SYSTEMS), "",
             f"Rater agreement (first two raters): sensible {_f(m['agreement']['sensible']['agreement'])} (kappa "
             f"{_f(m['agreement']['sensible']['kappa'])}), specific {_f(m['agreement']['specific']['agreement'])} (kappa "
             f"{_f(m['agreement']['specific']['kappa'])}) on {m['agreement']['sensible']['items']} items.", "", "![blind ratings](ratings.png)", ""]
    if topic:
        lines += [f"On-topic check (SmolLM2-135M PMI, threshold {topic['threshold']:.3f} calibrated on dev pairs): held-out human "
                  f"replies accepted {topic['human_true_accepted']:.3f}, the same replies after another context "
                  f"{topic['human_shuffled_accepted']:.3f}.", ""]
    sel = m["selection"]
    lines += ["Response selection (hits@1 among 20 on held-out conversation pairs): " + ", ".join(f"{k} {_f(v)}" for k, v in sel.items()), "",
              "## Style", "",
              markdown_table(["figure", "value"], [[k, _f(v) if isinstance(v, float) else v] for k, v in m["style"].items() if k != "styles"]), "",
              "## Memory", "",
              f"Held-out recall checks: {memory['recalled']:.3f} of {memory['checks']} (" +
              ", ".join(f"{k} {v:.2f}" for k, v in memory["by_slot"].items()) + ").", ""]
    if memory["failures"]:
        lines += markdown_table(["check", "conversation", "reply", "expected"],
                                [[f["id"], " / ".join(f["turns"]), f["reply"], f["expected"]] for f in memory["failures"][:10]]).splitlines() + [""]
    lines += [f"Where the served replies came from: {m['served_sources']}", "", "## Targets", "", targets_table(rows), "",
              "## Replies (first 12 single prompts)", ""]
    by = {}
    for r in records:
        if r["turn"] == 0 and len(r["context"]) == 1:
            by.setdefault(r["id"], {})[r["system"]] = r["reply"]
            by[r["id"]]["prompt"] = r["context"][-1]
    lines += markdown_table(["prompt", *SYSTEMS], [[v["prompt"], *[v.get(s, "") for s in SYSTEMS]] for v in list(by.values())[:12]]).splitlines()
    return "\n".join(lines) + "\n"
