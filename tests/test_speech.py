"""Speech in and out of the robot (irobotics.apps.stt, ngram, stt_corpus, speech): the ARPA builder against its
formula, WAV reading, eSpeak NG's WAV header, pronunciations, the domain corpus and real transcriptions."""

from __future__ import annotations

import io
import json
import shutil
import wave
from pathlib import Path

import numpy as np
import pytest

from irobotics.apps.ngram import NGramCounts, arpa_prob, build_arpa
from irobotics.apps.speech import fix_wav_header, synthesize
from irobotics.apps.stt import espeak_to_arpabet, read_wav, wav16
from irobotics.apps.stt_corpus import TEMPLATES, domain_sentences, normalise, number_words
from irobotics.errors import ConfigError

ROOT = Path(__file__).resolve().parent.parent
ESPEAK = shutil.which("espeak-ng") is not None

SENTS = [s.split() for s in ("what time is it", "what is the time", "what is the weather in paris", "play some music",
                             "what is it", "play some jazz music", "take a photo")]


@pytest.mark.parametrize("order", [1, 2, 3])
def test_witten_bell_is_a_distribution_and_arpa_backoff_reproduces_it(order):
    m = NGramCounts(SENTS, order)
    arpa = build_arpa(SENTS, order)
    for h in [(), ("what",), ("<s>", "what"), ("is", "the"), ("unseen", "words"), ("play", "some")]:
        probs = [m.prob(w, h) for w in m.vocab]
        assert sum(probs) == pytest.approx(1.0, abs=1e-9) and min(probs) > 0
        for w in m.vocab:
            assert arpa_prob(arpa, w, h) == pytest.approx(m.prob(w, h), rel=2e-5)
    assert arpa.startswith("\\data\\\n") and arpa.rstrip().endswith("\\end\\")


def test_witten_bell_formula_by_hand():
    m = NGramCounts(SENTS, 2)
    # after "some": "music" once, "jazz" once -> c(h) = 2, T(h) = 2
    p_uni = m.prob("music")
    assert m.prob("music", ["some"]) == pytest.approx((1 + 2 * p_uni) / (2 + 2))
    assert m.backoff(("some",)) == pytest.approx(2 / 4)
    n, t, v = m.n_tokens, m.n_types, len(m.vocab)
    assert p_uni == pytest.approx((2 + t / v) / (n + t))  # "music" is seen twice


def test_weights_scale_counts():
    a = NGramCounts([["a", "b"], ["a", "b"]], 2)
    b = NGramCounts([["a", "b"]], 2, weights=[2.0])
    assert a.prob("b", ["a"]) == pytest.approx(b.prob("b", ["a"]))


def test_read_wav_formats_and_errors():
    t = np.arange(22050) / 22050
    tone = 0.5 * np.sin(2 * np.pi * 440 * t)
    pcm16 = read_wav(wav16((tone * 32767).astype(np.int16), 22050))
    assert pcm16.dtype == np.int16 and len(pcm16) == 16000 and 15000 < np.abs(pcm16).max() < 17000
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:  # 8-bit stereo 8 kHz
        w.setnchannels(2)
        w.setsampwidth(1)
        w.setframerate(8000)
        w.writeframes(np.repeat((0.5 * np.sin(np.arange(8000) * 0.3) * 127 + 128).astype(np.uint8), 2).tobytes())
    assert len(read_wav(buf.getvalue())) == 16000
    # IEEE float (format 3), which the wave module refuses
    x = tone.astype("<f4")[:16000]
    head = (b"RIFF" + (36 + 4 * len(x)).to_bytes(4, "little") + b"WAVEfmt " + (16).to_bytes(4, "little") +
            (3).to_bytes(2, "little") + (1).to_bytes(2, "little") + (16000).to_bytes(4, "little") + (64000).to_bytes(4, "little") +
            (4).to_bytes(2, "little") + (32).to_bytes(2, "little") + b"data" + (4 * len(x)).to_bytes(4, "little"))
    f = read_wav(head + x.tobytes())
    assert len(f) == 16000 and abs(int(f.max()) - 16383) < 50
    with pytest.raises(ConfigError, match="audio: not a WAV file"):
        read_wav(b"hello" * 20)
    with pytest.raises(ConfigError, match=r"audio: 31.0 s is over the limit of 30 s"):
        read_wav(wav16(np.zeros(31 * 16000, np.int16)))
    with pytest.raises(ConfigError, match="too short"):
        read_wav(wav16(np.zeros(100, np.int16)))


def test_fix_wav_header_of_a_streamed_wav():
    good = wav16(np.zeros(1000, np.int16))
    streamed = good[:4] + (0x7FFFF024).to_bytes(4, "little") + good[8:40] + (0x7FFFF000).to_bytes(4, "little") + good[44:]
    assert fix_wav_header(streamed) == good
    assert fix_wav_header(b"not a wav") == b"not a wav"


@pytest.mark.skipif(not ESPEAK, reason="needs espeak-ng")
def test_espeak_wav_reads_back_its_duration():
    wav = synthesize("The robot reads its own header correctly.")
    with wave.open(io.BytesIO(wav)) as w:
        n, rate = w.getnframes(), w.getframerate()
        assert len(w.readframes(n)) == 2 * n
    assert n == (len(wav) - 44) // 2 and 1.0 < n / rate < 5.0


def test_espeak_phonemes_to_arpabet():
    assert espeak_to_arpabet("h,oUmi:;@st'A:siz") == "HH OW M IY AH S T AA S IY Z".split()
    assert espeak_to_arpabet("tS'i:p") == ["CH", "IY", "P"] and espeak_to_arpabet("dZ'VdZ") == ["JH", "AH", "JH"]
    assert espeak_to_arpabet("b'0t#@L") == ["B", "AA", "T", "AH", "L"]


def test_normalise_and_numbers():
    assert normalise("What's the time in Bogotá? It's 5 past 12!") == ["what's", "the", "time", "in", "bogota", "it's",
                                                                      "five", "past", "twelve"]
    assert number_words(1999) == "nineteen ninety nine" and number_words(2005) == "two thousand five"
    assert number_words(342) == "three hundred forty two"


def test_domain_corpus_covers_the_functions_and_reads_no_held_out_file(monkeypatch):
    import builtins

    opened = []
    real_open = builtins.open

    def spy(path, *a, **kw):
        opened.append(str(path))
        return real_open(path, *a, **kw)

    monkeypatch.setattr(builtins, "open", spy)
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **kw: (opened.append(str(self)), real_open(self, *a, **kw).read())[1])
    sents = domain_sentences(per_template=2)
    assert set(TEMPLATES) == {"information_retrieval", "weather", "time", "news", "related_topics", "map", "music", "photo"}
    assert not [p for p in opened if "qa_eval" in p or "chat_eval" in p]
    text = {" ".join(s) for s, _ in sents}
    assert "what time is it" in text and "take a photo" in text and "good morning" in text
    assert all(w > 0 and s for s, w in sents)


# a few dev requests (data/qa_eval/routing_dev.jsonl) that the recognizer hears word for word from eSpeak NG
EXACT = [("is it going to rain later", "en-us", 150), ("how windy is it outside", "en-us", 150),
         ("where is australia on the map", "en-us+f3", 175), ("can you play a tune for me", "en-us+f3", 175)]


@pytest.fixture(scope="module")
def transcriber():
    from irobotics.apps.stt import shared_transcriber

    return shared_transcriber("pocketsphinx")


@pytest.mark.skipif(not ESPEAK, reason="needs espeak-ng to speak the requests")
def test_dev_requests_transcribe_exactly(transcriber):
    dev = {json.loads(line)["text"] for line in (ROOT / "data" / "qa_eval" / "routing_dev.jsonl").read_text().splitlines()}
    for text, voice, speed in EXACT:
        assert text in dev
        heard = transcriber.transcribe(synthesize(text, voice=voice, speed=speed), "qa")
        assert heard.text == " ".join(normalise(text)), (text, voice)
        assert heard.decode_seconds < 2.0


def test_transcriber_hears_nothing_in_silence_and_checks_the_mode(transcriber):
    assert transcriber.transcribe(wav16(np.zeros(16000, np.int16)), "qa").text == ""
    with pytest.raises(ConfigError, match="mode: unknown mode 'poetry'"):
        transcriber.transcribe(wav16(np.zeros(16000, np.int16)), "poetry")


def test_language_model_vocabulary_is_pronounceable(transcriber):
    m = transcriber.model
    words = {line.split()[0].split("(")[0] for line in m.dictionary}
    assert set(m.vocabulary) == words and {"taipei", "weather", "photo"} <= words
    assert set(m.arpa) == {"qa", "chitchat"}
    qa_vocab = {line.split("\t")[1] for line in m.arpa["qa"].split("\\2-grams:")[0].splitlines() if "\t" in line}
    assert "weather" in qa_vocab and len(qa_vocab) < len(m.vocabulary)
