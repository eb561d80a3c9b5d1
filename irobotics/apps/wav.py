"""Audio in for speech to text (Wu et al. 2019, Section III-C): a WAV file as 16 kHz mono int16 samples, the
dialogue modes a recognizer is told, and what it returns; shared by both engines (:mod:`irobotics.apps.stt`,
:mod:`irobotics.apps.whisper_stt`).

* :func:`read_wav`: a WAV file (PCM 8/16/24/32-bit or 32-bit float, any rate, mono or more channels) as 16 kHz mono
  int16; a :class:`~irobotics.errors.ConfigError` naming ``audio`` otherwise. :func:`wav16` writes samples back.
"""

from __future__ import annotations

import io
import wave
from dataclasses import dataclass

import numpy as np

from irobotics.errors import ConfigError

RATE = 16000
MAX_AUDIO_SECONDS = 30.0


def read_wav(data: bytes, max_seconds: float = MAX_AUDIO_SECONDS) -> np.ndarray:
    """16 kHz mono int16 samples of the WAV file ``data``; a ``ConfigError`` naming what is wrong with it."""
    if len(data) < 44 or data[:4] != b"RIFF" or data[8:12] != b"WAVE":
        raise ConfigError("audio: not a WAV file (no RIFF/WAVE header); send a WAV file as audio/wav")
    try:
        with wave.open(io.BytesIO(data)) as w:
            ch, width, rate, n = w.getnchannels(), w.getsampwidth(), w.getframerate(), w.getnframes()
            raw = w.readframes(n)
    except wave.Error as exc:
        if "unknown format: 3" in str(exc):  # IEEE float, which the wave module does not read
            return _read_float_wav(data, max_seconds)
        raise ConfigError(f"audio: unreadable WAV ({exc}); send 16-bit PCM") from exc
    except EOFError as exc:
        raise ConfigError("audio: the WAV file is cut short") from exc
    if rate < 8000 or rate > 192000:
        raise ConfigError(f"audio: sample rate {rate} Hz is outside 8000-192000 Hz")
    if width == 1:
        x = (np.frombuffer(raw, np.uint8).astype(np.float32) - 128) / 128
    elif width == 2:
        x = np.frombuffer(raw[: len(raw) // 2 * 2], "<i2").astype(np.float32) / 32768
    elif width == 3:
        b = np.frombuffer(raw[: len(raw) // 3 * 3], np.uint8).reshape(-1, 3).astype(np.int32)
        x = ((b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)) << 8 >> 8).astype(np.float32) / 8388608
    else:
        x = np.frombuffer(raw[: len(raw) // 4 * 4], "<i4").astype(np.float32) / 2147483648
    return _to_16k(x, ch, rate, max_seconds)


def _read_float_wav(data: bytes, max_seconds: float) -> np.ndarray:
    pos, fmt, payload = 12, None, None
    while pos + 8 <= len(data):
        cid, size = data[pos:pos + 4], int.from_bytes(data[pos + 4:pos + 8], "little")
        body = data[pos + 8:pos + 8 + size]
        if cid == b"fmt ":
            fmt = body
        elif cid == b"data":
            payload = body
        pos += 8 + size + (size & 1)
    if fmt is None or payload is None or len(fmt) < 16:
        raise ConfigError("audio: the WAV file has no fmt or data chunk")
    ch, rate, bits = int.from_bytes(fmt[2:4], "little"), int.from_bytes(fmt[4:8], "little"), int.from_bytes(fmt[14:16], "little")
    if bits not in (32, 64):
        raise ConfigError(f"audio: {bits}-bit float WAV is not supported; send 16-bit PCM")
    dt = "<f4" if bits == 32 else "<f8"
    k = len(payload) // (bits // 8) * (bits // 8)
    return _to_16k(np.frombuffer(payload[:k], dt).astype(np.float32), ch, rate, max_seconds)


def _to_16k(x: np.ndarray, channels: int, rate: int, max_seconds: float) -> np.ndarray:
    if channels < 1:
        raise ConfigError("audio: the WAV file has no channels")
    x = x[: len(x) // channels * channels].reshape(-1, channels).mean(axis=1)
    seconds = len(x) / rate
    if seconds > max_seconds:
        raise ConfigError(f"audio: {seconds:.1f} s is over the limit of {max_seconds:g} s")
    if len(x) < rate // 10:
        raise ConfigError(f"audio: {seconds:.2f} s is too short to hold speech")
    if not np.isfinite(x).all():
        raise ConfigError("audio: the samples hold NaN or infinity")
    if rate != RATE:
        from math import gcd

        from scipy.signal import resample_poly

        g = gcd(RATE, rate)
        x = resample_poly(x, RATE // g, rate // g)
    return (np.clip(x, -1.0, 1.0) * 32767).astype(np.int16)


def wav16(samples: np.ndarray, rate: int = RATE) -> bytes:
    """16-bit mono WAV bytes of int16 (or [-1, 1] float) samples."""
    s = np.asarray(samples)
    if s.dtype != np.int16:
        s = (np.clip(s, -1.0, 1.0) * 32767).astype(np.int16)
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(s.astype("<i2").tobytes())
    return buf.getvalue()


@dataclass
class Transcript:
    text: str
    seconds: float  # length of the audio
    decode_seconds: float  # wall time of the decoding


MODES = ("qa", "chitchat")
