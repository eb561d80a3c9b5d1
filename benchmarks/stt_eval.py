"""Speech to text of the robot (docs/web.md, Wu et al. 2019 Section III-C): word error rate and QA routing from speech.

    python benchmarks/stt_eval.py --split test        # data/qa_eval/routing_test.jsonl -> benchmarks/results/stt_eval_test.json
    python benchmarks/stt_eval.py --split dev         # routing_dev.jsonl: the set the decoder settings were tuned on
    python benchmarks/stt_eval.py --split test --engine pocketsphinx --out benchmarks/results/stt_eval_test_pocketsphinx.json
    python benchmarks/stt_eval.py --split test --tts flite --no-peer   # the same requests in flite's voices (comparison)
    python benchmarks/stt_eval.py --data data/dialogue_intent/train.tsv --no-peer --out /tmp/stt_train.json \
        --transcripts benchmarks/results/stt_transcripts_intent_train.jsonl   # the classifier's training questions, heard

Every request ``{"id", "text", "function"}`` is spoken by eSpeak NG in each of :data:`VOICES` (voice, words per
minute), the WAV goes through the recognizer of ``--engine`` (default: the server's, :func:`irobotics.apps.stt.make_transcriber`:
Whisper where installed) exactly as ``POST /api/listen`` passes it, and
the transcript is scored against the text (both normalised by :func:`irobotics.apps.stt_corpus.normalise`):

* word error rate: (substitutions + deletions + insertions) / reference words, summed over the set (words normalised,
  contractions written out: :func:`words_of`);
* routed: the share of requests whose transcript the QA bot sends to the right function
  (``QABot.question(transcript).category == function``), next to the share for the typed text (the ceiling);
* the peer in the same run, on every ``--peer-every``-th utterance, next to the measured recognizer on the same ones:
  for Whisper, PocketSphinx with the robot's language models; for PocketSphinx, the same decoder with the wheel's
  generic US-English language model and full dictionary (it decodes about 7 times slower).

``--lw``, ``--wip`` (PocketSphinx) and ``--limit`` are for tuning on the dev split.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import platform
import shutil
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from _common import write_result  # noqa: E402  (benchmarks/ is on sys.path when a script runs)

VOICES = (("en-us", 150), ("en-us+f3", 175), ("en-gb+m3", 130), ("en-us+m7", 195))
FLITE_VOICES = (("slt", 0), ("rms", 0), ("awb", 0))  # flite's voices, built from recordings of people (--tts flite)


def flite(text: str, voice: str) -> bytes | None:
    """WAV bytes of ``text`` spoken by flite (Debian's ``flite``), or None."""
    import subprocess
    import tempfile

    exe = shutil.which("flite")
    if exe is None:
        return None
    with tempfile.NamedTemporaryFile(suffix=".wav") as f:
        res = subprocess.run([exe, "-voice", voice, "-o", f.name], input=text.encode(), capture_output=True, timeout=30)
        return Path(f.name).read_bytes() if res.returncode == 0 else None
log = logging.getLogger("stt_eval")


def edit_distance(ref: list[str], hyp: list[str]) -> int:
    prev = list(range(len(hyp) + 1))
    for i, r in enumerate(ref, 1):
        cur = [i] + [0] * len(hyp)
        for j, h in enumerate(hyp, 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (r != h))
        prev = cur
    return prev[-1]


def load_requests(path: Path) -> list[dict]:
    """``{id, text, function}`` rows of a JSON-lines file, or of a ``function<TAB>text`` file (``.tsv``: the
    classifier's training questions, ``data/dialogue_intent/train.tsv``)."""
    if path.suffix == ".tsv":
        out = []
        for k, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if line.strip():
                function, _, text = line.partition("\t")
                if not text.strip():
                    raise SystemExit(f"{path}:{k}: expected 'function<TAB>text'")
                out.append({"id": f"{path.stem}:{k}", "text": text.strip(), "function": function})
        return out
    rows = []
    for k, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip():
            continue
        row = json.loads(line)
        if not {"text", "function"} <= set(row):
            raise SystemExit(f"{path}:{k}: expected {{'id', 'text', 'function'}}, got {sorted(row)}")
        rows.append(row)
    return rows


CONTRACTIONS = {"let's": "let us", "i'm": "i am", "won't": "will not", "can't": "can not", "cannot": "can not"}
SUFFIXES = (("n't", " not"), ("'re", " are"), ("'ll", " will"), ("'ve", " have"), ("'d", " would"), ("'s", " is"))


def words_of(text: str) -> list[str]:
    """Normalised words for scoring: :func:`irobotics.apps.stt_corpus.normalise`, contractions written out
    ("what's" -> "what is", "don't" -> "do not"), so that a recognizer is not charged for the spelling of a word."""
    from irobotics.apps.stt_corpus import normalise

    out = []
    for w in normalise(text):
        w = CONTRACTIONS.get(w, w)
        for suf, full in SUFFIXES:
            if w.endswith(suf) and w not in CONTRACTIONS.values():
                w = w[: -len(suf)] + full
                break
        out.extend(w.split())
    return out


def score(rows: list[dict], hyps: list[str], qa) -> dict:
    edits = words = exact = routed = 0
    for row, hyp in zip(rows, hyps):
        ref, h = words_of(row["text"]), words_of(hyp)
        e = edit_distance(ref, h)
        edits += e
        words += len(ref)
        exact += e == 0
        routed += bool(hyp.strip()) and qa.question(hyp).category == row["function"]
    n = len(rows)
    return {"n": n, "wer": edits / max(words, 1), "sentence_accuracy": exact / max(n, 1), "routed": routed / max(n, 1)}


def generic_transcriber(settings, n: int):
    """The peer: the wheel's generic US-English language model and full dictionary, same front end and beams."""
    import queue

    import numpy as np
    from pocketsphinx import Config, Decoder

    from irobotics.apps.stt import RATE, Transcript, model_dir

    pool: queue.Queue = queue.Queue()
    for _ in range(n):
        pool.put(Decoder(Config(hmm=str(model_dir() / "en-us"), lm=str(model_dir() / "en-us.lm.bin"),
                                dict=str(model_dir() / "cmudict-en-us.dict"), loglevel="FATAL", beam=settings.beam,
                                wbeam=settings.wbeam, pbeam=settings.pbeam, topn=settings.topn, dither=settings.dither, seed=1)))

    def transcribe(pcm):
        pad = np.zeros(int(settings.pad_seconds * RATE), np.int16)
        d = pool.get()
        t0 = time.perf_counter()
        try:
            d.start_utt()
            d.process_raw(np.concatenate([pad, pcm, pad]).astype("<i2").tobytes(), full_utt=True)
            d.end_utt()
            h = d.hyp()
        finally:
            pool.put(d)
        return Transcript(h.hypstr if h else "", len(pcm) / RATE, time.perf_counter() - t0)

    return transcribe


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--split", choices=["dev", "test"], default="dev")
    ap.add_argument("--data", default=None, help="a JSONL file of {id, text, function} instead of data/qa_eval/routing_SPLIT.jsonl")
    ap.add_argument("--limit", type=int, default=None)
    ap.add_argument("--lw", type=float, default=None)
    ap.add_argument("--wip", type=float, default=None)
    ap.add_argument("--no-peer", action="store_true", help="skip the generic language model")
    ap.add_argument("--peer-every", type=int, default=8, help="the peer decodes every Nth utterance (it is slow: RTF ~1.5)")
    ap.add_argument("--tts", choices=["espeak-ng", "flite"], default="espeak-ng",
                    help="the speaker: eSpeak NG (the measurement) or flite's voices from recordings (for comparison)")
    ap.add_argument("--engine", choices=["whisper", "pocketsphinx"], default=None, help="default: the server's")
    ap.add_argument("--out", default=None)
    ap.add_argument("--transcripts", default=None,
                    help="also write every utterance's transcript here, JSON lines {id, text, function, voice, heard}")
    a = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(message)s")
    if shutil.which(a.tts) is None:
        raise SystemExit(f"{a.tts} is not installed (apt-get install {a.tts})")
    import torch

    torch.set_num_threads(1)
    from irobotics import load_checkpoint
    from irobotics.apps.knowledge import KnowledgeBase
    from irobotics.apps.qa import QABot
    from irobotics.apps.speech import synthesize
    from irobotics.apps.stt import DecoderSettings, Transcriber, default_engine, make_transcriber, read_wav

    path = Path(a.data) if a.data else ROOT / "data" / "qa_eval" / f"routing_{a.split}.jsonl"
    if not path.exists():
        raise SystemExit(f"{path}: missing (copy data/qa_eval/ into the checkout)")
    rows = load_requests(path)[: a.limit]
    qa = QABot(KnowledgeBase.load(), load_checkpoint(ROOT / "checkpoints" / "dialogue_intent"))
    settings = DecoderSettings()
    if a.lw is not None:
        settings.lw = a.lw
    if a.wip is not None:
        settings.wip = a.wip
    engine = a.engine or default_engine()
    tr = Transcriber(settings) if engine == "pocketsphinx" else make_transcriber(engine)

    t0 = time.perf_counter()
    voices = VOICES if a.tts == "espeak-ng" else FLITE_VOICES
    jobs = [(row, v, s) for v, s in voices for row in rows]
    speak = (lambda j: synthesize(j[0]["text"], voice=j[1], speed=j[2])) if a.tts == "espeak-ng" else (lambda j: flite(j[0]["text"], j[1]))
    with ThreadPoolExecutor(os.cpu_count() or 2) as ex:
        wavs = list(ex.map(speak, jobs))
    synth_s = time.perf_counter() - t0
    if any(w is None for w in wavs):
        raise SystemExit(f"{a.tts} failed on some requests")
    pcms = [read_wav(w) for w in wavs]

    def run(transcribe, workers: int) -> tuple[list[str], list[float]]:
        with ThreadPoolExecutor(workers) as ex:
            ts = list(ex.map(transcribe, pcms))
        return [t.text for t in ts], [t.decode_seconds / t.seconds for t in ts]

    hyps, rtf = run(lambda pcm: tr.transcribe_pcm(pcm, "qa"), tr.decoders)
    res: dict = {"data": str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path), "requests": len(rows),
                 "tts": a.tts, "voices": [f"{v} at {s} wpm" if s else v for v, s in voices], "engine": engine,
                 "load_seconds": tr.load_seconds}
    if engine == "pocketsphinx":
        res["settings"] = settings.__dict__
        res["language_model"] = {"words": len(tr.model.vocabulary), "from_espeak": len(tr.model.from_espeak),
                                 "digest": tr.model.digest}
    else:
        from irobotics.apps.whisper_stt import PROMPTS, WEIGHTS_SHA256

        res["settings"] = {"model": "whisper-base (CTranslate2 int8)", "weights_sha256": WEIGHTS_SHA256,
                           "beam_size": tr.beam_size, "threads": tr.threads, "prompts": PROMPTS}
    res["measured"] = {"all": score(jobs_rows := [j[0] for j in jobs], hyps, qa), "per_voice": {}}
    for k, (v, s) in enumerate(voices):
        sl = slice(k * len(rows), (k + 1) * len(rows))
        res["measured"]["per_voice"][f"{v}@{s}"] = score(rows, hyps[sl], qa)
    res["measured"]["real_time_factor_median"] = sorted(rtf)[len(rtf) // 2]
    res["typed_text_routed"] = score(rows, [r["text"] for r in rows], qa)["routed"]
    if not a.no_peer:
        every = slice(None, None, a.peer_every)
        full_pcms, pcms = pcms, pcms[every]
        if engine == "pocketsphinx":
            peer_name, peer = "pocketsphinx, the wheel's generic language model", generic_transcriber(settings, tr.decoders)
            workers = tr.decoders
        else:
            peer_name, ps = "pocketsphinx, the robot's language models", Transcriber(settings)
            peer, workers = (lambda pcm: ps.transcribe_pcm(pcm, "qa")), ps.decoders
        ghyps, grtf = run(peer, workers)
        pcms = full_pcms
        res["peer"] = {"name": peer_name, "all": score(jobs_rows[every], ghyps, qa),
                       "same_utterances_measured": score(jobs_rows[every], hyps[every], qa),
                       "every": a.peer_every, "real_time_factor_median": sorted(grtf)[len(grtf) // 2]}
    res["examples"] = [{"text": j[0]["text"], "voice": f"{j[1]}@{j[2]}", "heard": h, "function": j[0]["function"],
                        "routed_to": qa.question(h).category if h.strip() else None}
                       for j, h in zip(jobs, hyps) if j[0]["text"].lower().strip("?!. ") != h][:60]
    if a.transcripts:
        with open(a.transcripts, "w") as f:
            for j, h in zip(jobs, hyps):
                f.write(json.dumps({"id": j[0].get("id"), "text": j[0]["text"], "function": j[0]["function"],
                                    "voice": f"{j[1]}@{j[2]}", "heard": h}) + "\n")
    res["targets"] = {"routed>=0.90": res["measured"]["all"]["routed"] >= 0.90, "wer<=0.20": res["measured"]["all"]["wer"] <= 0.20}
    res["machine"] = {"cpus": os.cpu_count(), "platform": platform.platform(), "load_average_1min": os.getloadavg()[0]}
    res["synthesis_seconds"] = synth_s
    res["date"] = time.strftime("%Y-%m-%d")
    out = a.out or f"benchmarks/results/stt_eval_{a.split}{'' if a.tts == 'espeak-ng' else '_' + a.tts}.json"
    write_result(ROOT / out, res)
    r = res["measured"]["all"]
    log.info(engine + ": WER %.3f, sentence accuracy %.3f, routed %.3f (typed text %.3f)", r["wer"], r["sentence_accuracy"],
             r["routed"], res["typed_text_routed"])
    for k, v in res["measured"]["per_voice"].items():
        log.info("  %s: WER %.3f, routed %.3f", k, v["wer"], v["routed"])
    if "peer" in res:
        g, same = res["peer"]["all"], res["peer"]["same_utterances_measured"]
        log.info("peer %s (every %d-th utterance): WER %.3f, routed %.3f; %s on the same: WER %.3f, routed %.3f",
                 res["peer"]["name"], a.peer_every, g["wer"], g["routed"], engine, same["wer"], same["routed"])


if __name__ == "__main__":
    main()
