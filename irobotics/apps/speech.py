"""Sound of the robot (Wu et al. 2019, Section III-C): text to speech through eSpeak NG, and the short tunes of the
QA bot's "playing music" function.

* :func:`tts_available` / :func:`synthesize`: ``espeak-ng --stdout`` (a Debian package; the text goes through
  stdin, never the command line) gives a WAV; without the program ``synthesize`` returns None and the robot
  runs silent. eSpeak NG streams its WAV and writes placeholder sizes into the header (0x7FFFF000 data bytes);
  :func:`fix_wav_header` writes the true sizes, so a player reads the right duration.
* Speech to text (the other direction) is :mod:`irobotics.apps.stt`.
* :func:`tune`: an 8-note melody (16-bit mono WAV, 22.05 kHz) drawn from a seed on a major scale for a
  happy tune and a natural minor scale for a sad one, each note a sine with its octave and a decaying envelope.
"""

from __future__ import annotations

import io
import shutil
import subprocess
import wave

import numpy as np

MAX_SPEECH_CHARS = 600
RATE = 22050


def tts_available() -> bool:
    return shutil.which("espeak-ng") is not None


def synthesize(text: str, voice: str = "en-us", speed: int = 160, timeout: float = 10.0) -> bytes | None:
    """WAV bytes of ``text`` spoken by eSpeak NG, or None when it is not installed or fails."""
    exe = shutil.which("espeak-ng")
    text = (text or "").strip()[:MAX_SPEECH_CHARS]
    if exe is None or not text:
        return None
    try:
        out = subprocess.run([exe, "--stdout", "-v", voice, "-s", str(int(speed))], input=text.encode("utf-8"),
                             capture_output=True, timeout=timeout, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return fix_wav_header(out.stdout) if out.returncode == 0 and out.stdout[:4] == b"RIFF" else None


def fix_wav_header(data: bytes) -> bytes:
    """``data`` with the RIFF size and the data chunk's size set to what the bytes hold (a streamed WAV, as eSpeak NG
    writes to stdout, carries placeholders there); unchanged when it is not a RIFF/WAVE file."""
    if len(data) < 12 or data[:4] != b"RIFF" or data[8:12] != b"WAVE":
        return data
    buf = bytearray(data)
    pos = 12
    while pos + 8 <= len(buf):
        cid, size = bytes(buf[pos:pos + 4]), int.from_bytes(buf[pos + 4:pos + 8], "little")
        if cid == b"data":
            size = len(buf) - pos - 8
            if size % 2 and len(buf) > pos + 8:  # whole 16-bit frames only
                size -= 1
                del buf[pos + 8 + size:]
            buf[pos + 4:pos + 8] = size.to_bytes(4, "little")
            break
        pos += 8 + size + (size & 1)
    buf[4:8] = (len(buf) - 8).to_bytes(4, "little")
    return bytes(buf)


def wav_bytes(samples: np.ndarray, rate: int = RATE) -> bytes:
    pcm = (np.clip(samples, -1.0, 1.0) * 32767).astype("<i2")
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(pcm.tobytes())
    return buf.getvalue()


MAJOR = (0, 2, 4, 5, 7, 9, 11, 12)
MINOR = (0, 2, 3, 5, 7, 8, 10, 12)


def melody(seed: int, happy: bool = True, notes: int = 8) -> list[float]:
    """Note frequencies (Hz) of a tune: a random walk on the scale from A4 (major) or A3 (minor), ending on the tonic."""
    rng = np.random.default_rng(int(seed))
    scale = MAJOR if happy else MINOR
    root = 440.0 if happy else 220.0
    i, out = 0, []
    for k in range(notes):
        i = 0 if k == notes - 1 else int(np.clip(i + rng.integers(-2, 3), 0, len(scale) - 1))
        out.append(root * 2 ** (scale[i] / 12))
    return out


def tune(seed: int = 0, happy: bool = True, note_seconds: float = 0.25) -> bytes:
    """The WAV bytes of :func:`melody`."""
    n = int(RATE * note_seconds)
    t = np.arange(n) / RATE
    env = np.exp(-4.0 * t / note_seconds) * np.minimum(1.0, t / 0.01)
    parts = [(0.6 * np.sin(2 * np.pi * f * t) + 0.2 * np.sin(4 * np.pi * f * t)) * env for f in melody(seed, happy)]
    return wav_bytes(np.concatenate(parts) * 0.8)
