"""Speech to text of the robot (Wu et al. 2019, Section III-C, Fig. 2: "what the human says will be transferred into
text by speech-to-text module"), offline. Two engines (:func:`make_transcriber`): Whisper base
(:mod:`irobotics.apps.whisper_stt`, the default where its weights are installed) and, described here, CMU
PocketSphinx (the ``pocketsphinx`` wheel, which ships its US-English acoustic model and the CMU pronouncing
dictionary) with the robot's own language model.

* :func:`read_wav`: a WAV file (PCM 8/16/24/32-bit or 32-bit float, any rate, mono or more channels) as 16 kHz mono
  int16; a :class:`~irobotics.errors.ConfigError` naming ``audio`` otherwise.
* The language model is a Witten-Bell trigram (:mod:`irobotics.apps.ngram`) of the dialogue domain's sentences
  (:mod:`irobotics.apps.stt_corpus`: the QA requests of the 8 functions and chit-chat); the wheel's generic model
  transcribes short requests poorly ("what time is it" spoken by eSpeak NG came out as "well i").
* Its vocabulary is what it can pronounce: the dictionary's pronunciations, and for a word the dictionary lacks
  (city names such as "Hsinchu") the phonemes eSpeak NG gives it (``espeak-ng -x``), mapped to the acoustic model's
  ARPAbet phones by :func:`espeak_to_arpabet`; a word neither knows is left out of the model.
* :class:`Transcriber` builds the models once per process (a few seconds), writes them with the reduced dictionary
  into a temporary folder and decodes in a small pool of worker processes (one per core by default): PocketSphinx
  holds Python's interpreter lock while it decodes, and in the server's own process a decoding would stall every
  other request.
"""

from __future__ import annotations

import atexit
import hashlib
import logging
import os
import re
import shutil
import subprocess
import tempfile
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from irobotics.apps.wav import MAX_AUDIO_SECONDS, MODES, RATE, Transcript, read_wav, wav16  # noqa: F401  (re-exported)
from irobotics.errors import ConfigError

log = logging.getLogger(__name__)


# eSpeak NG's English phoneme mnemonics (``espeak-ng -x``) -> the acoustic model's ARPAbet phones
ESPEAK_PHONES: dict[str, tuple[str, ...]] = {
    "aI@": ("AY", "ER"), "aI3": ("AY", "ER"), "aU@": ("AW", "ER"), "i@3": ("IY", "R"), "eI@": ("EY", "ER"),
    "A@": ("AA", "R"), "A:": ("AA",), "O@": ("AO", "R"), "o@": ("AO", "R"), "O:": ("AO",), "e@": ("EH", "R"),
    "i@": ("IY", "R"), "U@": ("UH", "R"), "3:": ("ER",), "@L": ("AH", "L"), "@2": ("AH",), "@5": ("AH",), "a#": ("AH",),
    "aI": ("AY",), "aU": ("AW",), "eI": ("EY",), "oU": ("OW",), "OI": ("OY",), "i:": ("IY",), "u:": ("UW",),
    "I#": ("IH",), "I2": ("IH",), "tS": ("CH",), "dZ": ("JH",), "t#": ("T",), "d#": ("D",), "n-": ("N",),
    "l-": ("L",), "r-": ("R",), "aa": ("AE",), "0": ("AA",), "3": ("ER",), "@": ("AH",), "a": ("AE",), "A": ("AA",),
    "e": ("EH",), "E": ("EH",), "i": ("IY",), "I": ("IH",), "O": ("AO",), "o": ("OW",), "u": ("UW",), "U": ("UH",),
    "V": ("AH",), "p": ("P",), "b": ("B",), "t": ("T",), "d": ("D",), "k": ("K",), "g": ("G",), "f": ("F",),
    "v": ("V",), "T": ("TH",), "D": ("DH",), "s": ("S",), "z": ("Z",), "S": ("SH",), "Z": ("ZH",), "h": ("HH",),
    "m": ("M",), "n": ("N",), "N": ("NG",), "l": ("L",), "r": ("R",), "j": ("Y",), "w": ("W",), "x": ("K",),
    "L": ("AH", "L"), "C": ("HH",), "Q": ("AA",), "y": ("Y", "UW"), "W": ("W",),
}
_ESPEAK_KEYS = sorted(ESPEAK_PHONES, key=len, reverse=True)
_IGNORED = set("',;%=_:!#?-|^") | {" "}


def espeak_to_arpabet(phonemes: str) -> list[str]:
    """ARPAbet phones of an ``espeak-ng -x`` transcription (stress, length and syllable marks dropped; longest
    mnemonic first: ``"h'oUmi:;@st'A:siz"`` -> HH OW M IY AH S T AA S IY Z)."""
    out: list[str] = []
    i = 0
    while i < len(phonemes):
        for k in _ESPEAK_KEYS:
            if phonemes.startswith(k, i):
                out.extend(ESPEAK_PHONES[k])
                i += len(k)
                break
        else:
            if phonemes[i] not in _IGNORED:
                log.debug("espeak phoneme %r not mapped", phonemes[i])
            i += 1
    return out


def espeak_pronunciations(words: list[str], timeout: float = 60.0) -> dict[str, list[str]]:
    """ARPAbet pronunciations of ``words`` from eSpeak NG (one process, a word per line); {} without it."""
    exe = shutil.which("espeak-ng")
    if exe is None or not words:
        return {}
    try:
        res = subprocess.run([exe, "-q", "-v", "en-us", "-x"], input="\n".join(words).encode(), capture_output=True,
                             timeout=timeout, check=False)
    except (OSError, subprocess.SubprocessError):
        return {}
    lines = [ln.strip() for ln in res.stdout.decode(errors="replace").splitlines() if ln.strip()]
    if res.returncode != 0 or len(lines) != len(words):
        log.warning("espeak-ng gave %d pronunciations for %d words; leaving those words out", len(lines), len(words))
        return {}
    return {w: p for w, ln in zip(words, lines) if (p := espeak_to_arpabet(ln))}


def model_dir() -> Path:
    from pocketsphinx import get_model_path

    return Path(get_model_path()) / "en-us"


def read_dictionary(path: Path | None = None) -> dict[str, list[str]]:
    """The CMU pronouncing dictionary of the wheel: word -> its pronunciation lines (``"R OW B AA T"``)."""
    path = path or model_dir() / "cmudict-en-us.dict"
    out: dict[str, list[str]] = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            parts = line.split(maxsplit=1)
            if len(parts) == 2:
                out.setdefault(re.sub(r"\(\d+\)$", "", parts[0]), []).append(parts[1].split("#")[0].strip())
    return out



@dataclass
class LanguageModel:
    """The ARPA text of each dialogue mode's model, the pronunciation lines of their vocabulary, what was left out."""

    arpa: dict[str, str]  # mode -> ARPA text
    dictionary: list[str]
    vocabulary: list[str]
    from_espeak: list[str]
    dropped: list[str]

    @property
    def digest(self) -> str:
        return hashlib.sha256(("".join(self.arpa[m] for m in sorted(self.arpa)) + "\n".join(self.dictionary)).encode()).hexdigest()[:16]


def build_language_model(order: int = 3, **corpus_kwargs) -> LanguageModel:
    """The robot's language models (module docstring): domain sentences -> pronounceable vocabulary -> ARPA, one per
    dialogue mode: ``"qa"`` the QA requests alone, ``"chitchat"`` chit-chat and QA requests (a person chatting may ask)."""
    from irobotics.apps.ngram import build_arpa
    from irobotics.apps.stt_corpus import domain_sentences

    corpus_kwargs.pop("modes", None)
    sents = {m: domain_sentences(modes=("qa",) if m == "qa" else ("qa", "chitchat"), **corpus_kwargs) for m in MODES}
    cmu = read_dictionary()
    words = sorted({w for ss in sents.values() for s, _ in ss for w in s})
    missing = [w for w in words if w not in cmu]
    extra = espeak_pronunciations(missing)
    known = set(cmu) | set(extra)
    dropped = sorted(set(missing) - set(extra))
    arpa, vocab = {}, set()
    for m, ss in sents.items():
        # a sentence with a word nobody can pronounce is split around it (the rest still teaches the model)
        kept, weights = [], []
        for s, w in ss:
            part: list[str] = []
            for tok in s + [None]:
                if tok is not None and tok in known:
                    part.append(tok)
                    continue
                if part:
                    kept.append(part)
                    weights.append(w)
                part = []
        arpa[m] = build_arpa(kept, order, weights)
        vocab |= {w for s in kept for w in s}
    lines = []
    for w in sorted(vocab):
        prons = cmu.get(w) or [" ".join(extra[w])]
        for k, p in enumerate(prons):
            lines.append(f"{w} {p}" if k == 0 else f"{w}({k + 1}) {p}")
    log.info("language models: %d words (%d pronounced by espeak-ng, %d left out)", len(vocab),
             len([w for w in vocab if w in extra]), len(dropped))
    return LanguageModel(arpa, lines, sorted(vocab), sorted(set(extra) & vocab), dropped)


ENGINES = ("whisper", "pocketsphinx")


def default_engine() -> str:
    """Whisper (:mod:`irobotics.apps.whisper_stt`) where its weights are installed, else PocketSphinx."""
    from irobotics.apps.whisper_stt import whisper_available

    return "whisper" if whisper_available()[0] else "pocketsphinx"


def stt_available(engine: str | None = None) -> tuple[bool, str | None]:
    """Whether speech to text with ``engine`` (default: :func:`default_engine`) can run here, and why not."""
    engine = engine or default_engine()
    if engine not in ENGINES:
        return False, f"stt.engine: unknown engine {engine!r}; expected one of {list(ENGINES)}"
    if engine == "whisper":
        from irobotics.apps.whisper_stt import whisper_available

        return whisper_available()
    try:
        d = model_dir()
    except ImportError:
        return False, "pocketsphinx is not installed (pip install pocketsphinx)"
    if not (d / "en-us" / "mdef").exists() or not (d / "cmudict-en-us.dict").exists():
        return False, f"the pocketsphinx acoustic model is missing under {d}"
    return True, None


@dataclass
class DecoderSettings:
    """PocketSphinx settings (tuned on data/qa_eval/routing_dev.jsonl, benchmarks/stt_eval.py)."""

    lw: float = 9.0  # language-model weight
    wip: float = 2.0  # word insertion penalty
    beam: float = 1e-80
    wbeam: float = 1e-60
    pbeam: float = 1e-80
    topn: int = 8  # Gaussians scored per frame
    dither: bool = True  # a digital silence of exact zeros is no microphone's: +-1 LSB of noise (seeded by the audio's length)
    pad_seconds: float = 0.4  # silence put before and after the audio (the models expect a pause at both ends)


_WORKER: dict[str, Any] = {}


def _make_decoder(folder: str, settings: dict, modes: tuple[str, ...]):
    from pocketsphinx import Config, Decoder

    s = settings
    cfg = Config(hmm=str(model_dir() / "en-us"), lm=str(Path(folder) / "chitchat.lm"), dict=str(Path(folder) / "robot.dict"),
                 loglevel="FATAL", lw=s["lw"], wip=s["wip"], beam=s["beam"], wbeam=s["wbeam"], pbeam=s["pbeam"], topn=s["topn"])
    dec = Decoder(cfg)
    for m in modes:
        dec.add_lm_file(m, str(Path(folder) / f"{m}.lm"))
    return dec


def _init_worker(folder: str, settings: dict, modes: tuple[str, ...]) -> None:
    _WORKER["decoder"] = _make_decoder(folder, settings, modes)
    parent = os.getppid()

    def watch() -> None:  # a worker whose server is gone (killed, not shut down) ends too
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)

    threading.Thread(target=watch, daemon=True).start()


def _decode(audio: bytes, mode: str) -> tuple[str, float]:
    """In a worker process: the decoder's hypothesis for raw 16 kHz int16 ``audio`` and the seconds it took."""
    dec = _WORKER["decoder"]
    t0 = time.perf_counter()
    dec.activate_search(mode)
    dec.start_utt()
    dec.process_raw(audio, full_utt=True)
    dec.end_utt()
    hyp = dec.hyp()
    return (hyp.hypstr if hyp is not None else ""), time.perf_counter() - t0


class Transcriber:
    """Speech to text with the robot's language models; ``transcribe(wav_bytes, mode)`` is thread-safe.

    PocketSphinx holds Python's global interpreter lock while it decodes, which would stall every other request of the
    server for the length of a decoding; so the decoders run in ``decoders`` worker processes (one per core by
    default, started with ``spawn``), each with both language models loaded."""

    engine = "pocketsphinx"

    def __init__(self, settings: DecoderSettings | None = None, decoders: int | None = None,
                 model: LanguageModel | None = None):
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        ok, why = stt_available("pocketsphinx")
        if not ok:
            raise ConfigError(f"stt: {why}")
        t0 = time.perf_counter()
        self.settings = settings or DecoderSettings()
        self.model = model or build_language_model()
        self._dir = tempfile.TemporaryDirectory(prefix="irobotics-stt-")
        folder = Path(self._dir.name)
        (folder / "robot.dict").write_text("\n".join(self.model.dictionary) + "\n", encoding="utf-8")
        for m, text in self.model.arpa.items():
            (folder / f"{m}.lm").write_text(text, encoding="utf-8")
        n = decoders or max(1, min(4, os.cpu_count() or 1))
        args = (str(folder), asdict(self.settings), tuple(self.model.arpa))
        self._pool = ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"), initializer=_init_worker,
                                         initargs=args)
        for f in [self._pool.submit(_decode, np.zeros(1600, "<i2").tobytes(), "qa") for _ in range(n)]:
            f.result()  # every worker loaded and warm
        atexit.register(self.close)
        self.decoders = n
        self.load_seconds = time.perf_counter() - t0
        log.info("speech to text ready in %.1f s (%d decoder processes, %d words)", self.load_seconds, n,
                 len(self.model.vocabulary))

    def transcribe_pcm(self, pcm: np.ndarray, mode: str = "qa") -> Transcript:
        """The words heard in 16 kHz mono int16 samples under the language model of ``mode`` (lower case; "" when
        nothing was recognized)."""
        if mode not in MODES:
            raise ConfigError(f"mode: unknown mode {mode!r}; expected one of {list(MODES)}")
        pad = np.zeros(int(self.settings.pad_seconds * RATE), np.int16)
        audio = np.concatenate([pad, np.asarray(pcm, np.int16), pad]).astype("<i2")
        if self.settings.dither:  # deterministic: the same audio gives the same transcript
            noise = np.random.default_rng(len(audio)).integers(-1, 2, len(audio))
            audio = np.clip(audio.astype(np.int32) + noise, -32768, 32767).astype("<i2")
        text, seconds = self._pool.submit(_decode, audio.tobytes(), mode).result()
        words = [re.sub(r"\(\d+\)$", "", w) for w in text.split() if not w.startswith(("<", "["))]
        return Transcript(" ".join(words), len(pcm) / RATE, seconds)

    def transcribe(self, wav: bytes, mode: str = "qa") -> Transcript:
        """The words heard in a WAV file (any rate or channel count, :func:`read_wav`)."""
        return self.transcribe_pcm(read_wav(wav), mode)

    def close(self) -> None:
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._dir.cleanup()


_SHARED: dict[str, Any] = {}
_SHARED_LOCK = threading.Lock()


def make_transcriber(engine: str | None = None):
    """A new recognizer: ``"whisper"`` (:class:`irobotics.apps.whisper_stt.WhisperTranscriber`) or ``"pocketsphinx"``
    (:class:`Transcriber`); default :func:`default_engine`."""
    engine = engine or default_engine()
    ok, why = stt_available(engine)
    if not ok:
        raise ConfigError(f"stt: {why}")
    if engine == "whisper":
        from irobotics.apps.whisper_stt import WhisperTranscriber

        return WhisperTranscriber()
    return Transcriber()


def shared_transcriber(engine: str | None = None):
    """One recognizer per engine and process (its models are loaded once), :func:`make_transcriber`."""
    engine = engine or default_engine()
    with _SHARED_LOCK:
        if engine not in _SHARED:
            _SHARED[engine] = make_transcriber(engine)
        return _SHARED[engine]
